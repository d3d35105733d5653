//! Mutants of a program, generated from its naga IR: each one small change to the source text
//! (an arithmetic operator swapped, a comparison moved by its boundary, a literal perturbed, a
//! built-in replaced, a guard or a term dropped), placed by the span naga gives the expression,
//! so that it names the file, line and column it changes. The checks are then measured by the
//! mutants they kill (`pbrcheck mutate`, `score`).

pub mod score;

use crate::shader::{Program, Source};
use crate::Error;
use naga::{BinaryOperator, Expression, Function, Handle, Literal, MathFunction};
use std::ops::Range;

/// One mutant: the text at `range` of the composed source replaced by `with`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Mutant {
    /// The function the change is in.
    pub function: String,
    #[serde(skip)]
    pub range: Range<usize>,
    /// The text replaced, and what replaces it.
    pub from: String,
    pub with: String,
    /// What kind of change: "operator", "comparison", "literal", "built-in", "guard", "term".
    pub operator: &'static str,
    /// file:line:column of the change in the user's files.
    pub at: String,
}

impl Mutant {
    /// The source with this mutant's change.
    pub fn apply(&self, source: &Source) -> Source {
        source.replaced(self.range.clone(), &self.with)
    }
}

/// Every mutant of the functions `functions` of `program`, in source order.
pub fn mutants(program: &Program, functions: &[Handle<Function>]) -> Vec<Mutant> {
    let text = &program.source.text;
    let mut out = vec![];
    for &h in functions {
        let f = &program.module.functions[h];
        let name = f.name.clone().unwrap_or_default();
        // naga's span of a built-in call is its name's: the call runs to its closing bracket
        let span = |e: Handle<Expression>| {
            f.expressions
                .get_span(e)
                .to_range()
                .filter(|r| r.end <= text.len())
                .map(|r| call_extent(text, r))
        };
        for (e, expr) in f.expressions.iter() {
            let Some(r) = span(e) else { continue };
            let mut add = |operator: &'static str, range: Range<usize>, with: String| {
                let from = text[range.clone()].to_string();
                if from != with {
                    out.push(Mutant {
                        function: name.clone(),
                        at: program.locate(range.start as u32).to_string(),
                        range,
                        from,
                        with,
                        operator,
                    });
                }
            };
            match *expr {
                Expression::Binary { op, left, right } => {
                    let right_start = span(right).map(|r| r.start);
                    let Some((at, token)) = operator_token(text, r.clone(), op, right_start) else {
                        continue;
                    };
                    let tail = &text[at + token.len()..];
                    let compound = tail.starts_with('=') && !token.ends_with('=');
                    let op_range = at..at + token.len();
                    for w in swapped(op) {
                        let kind = if is_comparison(op) {
                            "comparison"
                        } else {
                            "operator"
                        };
                        add(kind, op_range.clone(), w.to_string());
                    }
                    // a sum's or difference's second term dropped: `a + b` → `a`
                    if matches!(op, BinaryOperator::Add | BinaryOperator::Subtract) && !compound {
                        if let Some(l) = span(left).filter(|l| l.start == r.start) {
                            add("term", r.clone(), text[l].to_string());
                        }
                    }
                }
                Expression::Literal(Literal::F32(x)) => {
                    for v in perturbed(x as f64) {
                        add("literal", r.clone(), literal(v, true));
                    }
                }
                Expression::Literal(Literal::AbstractFloat(x)) => {
                    for v in perturbed(x) {
                        add("literal", r.clone(), literal(v, false));
                    }
                }
                Expression::Math { fun, .. } => {
                    let call = &text[r.clone()];
                    let Some(args) = call_arguments(call) else {
                        continue;
                    };
                    let name_end = call.find('(').unwrap_or(0);
                    let first = args.first().map(|a| call[a.clone()].trim().to_string());
                    match fun {
                        MathFunction::Sqrt => add(
                            "built-in",
                            r.start..r.start + name_end,
                            "inverseSqrt".into(),
                        ),
                        MathFunction::InverseSqrt => {
                            add("built-in", r.start..r.start + name_end, "sqrt".into())
                        }
                        MathFunction::Max
                        | MathFunction::Min
                        | MathFunction::Clamp
                        | MathFunction::Saturate => {
                            if let Some(a) = first {
                                add("guard", r.clone(), format!("({a})"));
                            }
                        }
                        MathFunction::Pow if args.len() == 2 => {
                            let (b, y) =
                                (call[args[0].clone()].trim(), call[args[1].clone()].trim());
                            for d in ["+", "-"] {
                                add(
                                    "built-in",
                                    r.clone(),
                                    format!("{}({b}, ({y}) {d} 1.0)", &call[..name_end]),
                                );
                            }
                        }
                        _ => {}
                    }
                }
                _ => {}
            }
        }
    }
    out.sort_by_key(|m| (m.range.start, m.range.end));
    out.dedup_by(|a, b| a.range == b.range && a.with == b.with);
    out
}

fn is_comparison(op: BinaryOperator) -> bool {
    use BinaryOperator::*;
    matches!(op, Less | LessEqual | Greater | GreaterEqual)
}

/// What an operator is replaced by: + and −, × and ÷ for each other; a comparison by its
/// boundary's other side (< and ≤, > and ≥).
fn swapped(op: BinaryOperator) -> &'static [&'static str] {
    use BinaryOperator::*;
    match op {
        Add => &["-"],
        Subtract => &["+"],
        Multiply => &["/"],
        Divide => &["*"],
        Less => &["<="],
        LessEqual => &["<"],
        Greater => &[">="],
        GreaterEqual => &[">"],
        _ => &[],
    }
}

fn symbol(op: BinaryOperator) -> Option<&'static str> {
    use BinaryOperator::*;
    Some(match op {
        Add => "+",
        Subtract => "-",
        Multiply => "*",
        Divide => "/",
        Less => "<",
        LessEqual => "<=",
        Greater => ">",
        GreaterEqual => ">=",
        _ => return None,
    })
}

/// Where a binary expression's operator is in its text `range`: the last occurrence of its
/// symbol outside parentheses, brackets and template lists, before the right operand where
/// its span lies inside (a named `let` operand's span is its declaration's, elsewhere). A `-`
/// that is a sign (after another operator, a bracket or a comma) or an exponent's is skipped.
fn operator_token(
    text: &str,
    range: Range<usize>,
    op: BinaryOperator,
    right_start: Option<usize>,
) -> Option<(usize, &'static str)> {
    let sym = symbol(op)?;
    let end = right_start
        .filter(|&s| s > range.start && s <= range.end)
        .unwrap_or(range.end);
    let b = text.as_bytes();
    let (mut depth, mut found) = (0i32, None);
    let mut i = range.start;
    while i < end {
        let c = b[i];
        match c {
            b'(' | b'[' => depth += 1,
            b')' | b']' => depth -= 1,
            // a template list: `vec3<f32>`, `array<f32, 4>`
            b'<' if i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_') => depth += 1,
            b'>' if depth > 0 && b.get(i + 1) != Some(&b'=') && b[i - 1] != b' ' => depth -= 1,
            _ => {}
        }
        if depth == 0 && text[i..end].starts_with(sym) {
            let next = b.get(i + sym.len()).copied();
            let prev = text[range.start..i].trim_end().bytes().last();
            let longer = matches!(next, Some(b'=')) && sym.len() == 1 && is_comparison(op)
                || (sym == "<" || sym == ">") && matches!(next, Some(b'<') | Some(b'>'))
                || matches!(prev, Some(b'<') | Some(b'>') | Some(b'=') | Some(b'!'));
            let sign = sym == "-"
                && (prev.is_none_or(|p| b"+-*/(,<>=".contains(&p))
                    || (i >= 2 && matches!(b[i - 1], b'e' | b'E') && b[i - 2].is_ascii_digit()));
            if !longer && !sign {
                found = Some(i);
            }
        }
        i += 1;
    }
    found.map(|i| (i, sym))
}

/// A literal's perturbations: relative 10⁻⁶ and 10⁻³, doubled, its sign flipped; 0 becomes
/// 10⁻³ and 1 (a term that was meant to vanish, then one of unit size).
fn perturbed(x: f64) -> Vec<f64> {
    if x == 0.0 {
        vec![1e-3, 1.0]
    } else {
        vec![x * (1.0 + 1e-6), x * (1.0 + 1e-3), 2.0 * x, -x]
    }
}

/// A float literal's text: the shortest form that reads back as `v` (f32 suffixed where the
/// literal was), with a decimal point so that it stays a float.
fn literal(v: f64, f32_suffix: bool) -> String {
    let s = if f32_suffix {
        format!("{:?}", v as f32)
    } else {
        format!("{v:?}")
    };
    let s = if s.contains(['.', 'e', 'E', 'i', 'N']) {
        s
    } else {
        format!("{s}.0")
    };
    let s = if f32_suffix { format!("{s}f") } else { s };
    if v < 0.0 {
        format!("({s})")
    } else {
        s
    }
}

/// `range`, or where it is a callee's name followed by its arguments, through the closing
/// bracket.
fn call_extent(text: &str, range: Range<usize>) -> Range<usize> {
    let rest = &text[range.end..];
    if !rest.starts_with('(') {
        return range;
    }
    let mut depth = 0;
    for (i, c) in rest.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    return range.start..range.end + i + 1;
                }
            }
            _ => {}
        }
    }
    range
}

/// The byte ranges of a call's arguments in its text `name(a, b, ...)`, split at the commas
/// outside brackets.
fn call_arguments(call: &str) -> Option<Vec<Range<usize>>> {
    let open = call.find('(')?;
    let close = call.rfind(')')?;
    let mut out = vec![];
    let (mut depth, mut start) = (0i32, open + 1);
    for (i, c) in call.char_indices().take(close).skip(open + 1) {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            '<' if call[..i].ends_with(|p: char| p.is_ascii_alphanumeric()) => depth += 1,
            '>' if depth > 0 && !call[..i].ends_with(' ') => depth -= 1,
            ',' if depth == 0 => {
                out.push(start..i);
                start = i + 1;
            }
            _ => {}
        }
    }
    if !call[start..close].trim().is_empty() {
        out.push(start..close);
    }
    Some(out)
}

/// The mutants of what the function named `root` calls, directly or not, itself included.
pub fn mutants_of(program: &Program, root: &str) -> Result<Vec<Mutant>, Error> {
    let h = program
        .function(root)
        .ok_or_else(|| Error::input(format!("no function {root} in the shader")))?;
    let functions: Vec<_> = crate::shader::prune::reachable(program, &[h])
        .into_iter()
        .collect();
    Ok(mutants(program, &functions))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn program(text: &str) -> Program {
        Program::compile(Source::one("t.wgsl", text)).unwrap()
    }

    #[test]
    fn each_mutant_changes_one_place_and_compiles() {
        let p = program(
            "fn f(a: f32, b: f32) -> f32 {\n    let t = a * b;\n    if (t < 0.5) {\n        \
             return max(t, 1e-4);\n    }\n    return sqrt(t) + vec3<f32>(a - -b).x - b;\n}\n",
        );
        let ms = mutants_of(&p, "f").unwrap();
        let changes: Vec<(String, String)> = ms
            .iter()
            .map(|m| (m.from.clone(), m.with.clone()))
            .collect();
        for want in [
            ("*", "/"),
            ("<", "<="),
            ("max(t, 1e-4)", "(t)"),
            ("sqrt", "inverseSqrt"),
        ] {
            assert!(
                changes.contains(&(want.0.into(), want.1.into())),
                "{want:?} not in {changes:?}"
            );
        }
        assert!(
            changes
                .iter()
                .any(|(f, w)| f == "0.5" && w.starts_with("1.0")),
            "{changes:?}"
        );
        // the binary minus of `a - -b` is swapped, its sign is not taken for an operator
        let minus: Vec<_> = ms.iter().filter(|m| m.from == "-").collect();
        assert_eq!(minus.len(), 2, "{changes:?}");
        for m in &ms {
            assert!(m.at.starts_with("t.wgsl:"), "{}", m.at);
            let source = m.apply(&p.source);
            assert!(Program::compile(source).is_ok(), "{m:?} does not compile");
        }
    }

    #[test]
    fn a_named_operand_does_not_move_the_operator() {
        // the right operand is a `let` declared a line above: its span is there
        let p = program("fn g(a: f32) -> f32 {\n    let k = a + 1.0;\n    return a / k;\n}\n");
        let ms = mutants_of(&p, "g").unwrap();
        let div = ms
            .iter()
            .find(|m| m.from == "/")
            .expect("the quotient's operator");
        assert_eq!(div.at, "t.wgsl:3:14");
        assert_eq!(div.with, "*");
    }
}
