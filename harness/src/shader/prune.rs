//! The part of a program that some functions need: the functions they call, directly or not,
//! found in the naga IR's call graph, and the source with every other function blanked out.
//!
//! Blanking keeps every byte offset, so every line:column the pruned program reports is the
//! line:column of the file it came from.

use super::{Program, Source};
use crate::Error;
use naga::{Block, Function, Handle, Statement};
use std::collections::BTreeSet;

/// The functions `roots` call, directly or not, themselves included.
pub fn reachable(program: &Program, roots: &[Handle<Function>]) -> BTreeSet<Handle<Function>> {
    let mut seen = BTreeSet::new();
    let mut todo: Vec<Handle<Function>> = roots.to_vec();
    while let Some(f) = todo.pop() {
        if seen.insert(f) {
            calls(&program.module.functions[f].body, &mut todo);
        }
    }
    seen
}

fn calls(block: &Block, out: &mut Vec<Handle<Function>>) {
    for s in block.iter() {
        match s {
            Statement::Call { function, .. } => out.push(*function),
            Statement::Block(b) => calls(b, out),
            Statement::If { accept, reject, .. } => {
                calls(accept, out);
                calls(reject, out);
            }
            Statement::Switch { cases, .. } => cases.iter().for_each(|c| calls(&c.body, out)),
            Statement::Loop {
                body, continuing, ..
            } => {
                calls(body, out);
                calls(continuing, out);
            }
            _ => {}
        }
    }
}

/// `program` with only what the functions named `roots` need (`pruned`), parsed and validated.
pub fn prune(program: &Program, roots: &[&str]) -> Result<Program, Error> {
    Program::compile(pruned(program, roots)?)
}

/// The source of `program` with only what the functions named `roots` need: every other
/// function's text, with the comment lines and attributes just above it, replaced by spaces
/// (newlines kept). Constants, structs and aliases stay: they cost nothing at run time.
pub fn pruned(program: &Program, roots: &[&str]) -> Result<Source, Error> {
    let handles = roots
        .iter()
        .map(|r| {
            program
                .function(r)
                .ok_or_else(|| Error::Internal(format!("{r} is not in the module")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let keep = reachable(program, &handles);
    let text = &program.source.text;
    let mut pruned = text.clone().into_bytes();
    for (h, _) in program.module.functions.iter() {
        if keep.contains(&h) {
            continue;
        }
        let Some(r) = program.module.functions.get_span(h).to_range() else {
            continue;
        };
        let start = declaration_start(text, r.start);
        for b in &mut pruned[start..r.end.min(text.len())] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    }
    let text = String::from_utf8(pruned).map_err(|e| Error::Internal(e.to_string()))?;
    let mut source = program.source.clone();
    source.text = text;
    Ok(source)
}

/// Where a function's declaration begins: the start of the line of its `fn`, or of the comment
/// lines and attribute lines right above it.
fn declaration_start(text: &str, fn_at: usize) -> usize {
    let mut start = text[..fn_at].rfind('\n').map_or(0, |p| p + 1);
    while start > 0 {
        let above = text[..start - 1].rfind('\n').map_or(0, |p| p + 1);
        let line = text[above..start - 1].trim_start();
        if line.starts_with("//") || line.starts_with('@') {
            start = above;
        } else {
            break;
        }
    }
    start
}

/// The pruned program's text as a file to read: the blanked runs of lines folded to one empty
/// line, trailing spaces gone.
pub fn readable(source: &Source) -> String {
    let mut out = String::new();
    let mut blank = 0;
    for line in source.text.lines() {
        let line = line.trim_end();
        if line.is_empty() {
            blank += 1;
            if blank > 1 {
                continue;
            }
        } else {
            blank = 0;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}
