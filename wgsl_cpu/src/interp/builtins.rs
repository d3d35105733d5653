//! Operators, built-in functions and conversions over columns.

use super::error::{unsupported, Res};
use super::val::*;
use crate::{lanes, Real, Tri};
use naga::{BinaryOperator as Bo, MathFunction as Mf, ScalarKind};

pub(super) fn binary<R: Real>(op: Bo, a: &Val<R>, b: &Val<R>, span: Option<u32>) -> Res<Val<R>> {
    // component-wise, or a scalar with a vector: anything else is a matrix product
    let (ka, kb) = (a.comps(), b.comps());
    if ka != kb && ka > 1 && kb > 1 {
        return unsupported("matrix arithmetic", span);
    }
    Ok(match (a, b) {
        (Val::F(a), Val::F(b)) => match op {
            Bo::Add => Val::F(each2(a, b, lanes::add)),
            Bo::Subtract => Val::F(each2(a, b, lanes::sub)),
            Bo::Multiply => Val::F(each2(a, b, lanes::mul)),
            Bo::Divide => Val::F(each2(a, b, lanes::div)),
            Bo::Less => Val::B(each2(a, b, lanes::lt)),
            Bo::LessEqual => Val::B(each2(a, b, lanes::le)),
            Bo::Greater => Val::B(each2(a, b, lanes::gt)),
            Bo::GreaterEqual => Val::B(each2(a, b, lanes::ge)),
            Bo::Equal => Val::B(each2(a, b, lanes::eq)),
            Bo::NotEqual => Val::B(each2(a, b, lanes::ne)),
            _ => return unsupported(format!("the float operator {op:?}"), span),
        },
        (Val::I(a, s), Val::I(b, _)) => {
            let s = *s;
            let ar = |f: fn(i64, i64) -> i64| Val::I(zip_cols(a, b, |x, y| wrap(f(x, y), s)), s);
            match op {
                Bo::Add => ar(|x, y| x + y),
                Bo::Subtract => ar(|x, y| x - y),
                Bo::Multiply => ar(|x, y| x.wrapping_mul(y)),
                // WGSL: integer division by zero yields the dividend.
                Bo::Divide => ar(|x, y| if y == 0 { x } else { x / y }),
                Bo::Modulo => ar(|x, y| if y == 0 { 0 } else { x % y }),
                Bo::And => ar(|x, y| x & y),
                Bo::InclusiveOr => ar(|x, y| x | y),
                Bo::ExclusiveOr => ar(|x, y| x ^ y),
                Bo::ShiftLeft => ar(|x, y| x << (y & 31)),
                Bo::ShiftRight => ar(|x, y| x >> (y & 31)),
                Bo::Less => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x < y))),
                Bo::LessEqual => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x <= y))),
                Bo::Greater => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x > y))),
                Bo::GreaterEqual => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x >= y))),
                Bo::Equal => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x == y))),
                Bo::NotEqual => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x != y))),
                _ => return unsupported(format!("the integer operator {op:?}"), span),
            }
        }
        (Val::B(a), Val::B(b)) => match op {
            Bo::LogicalAnd | Bo::And => Val::B(zip_cols(a, b, |x, y| x.and(y))),
            Bo::LogicalOr | Bo::InclusiveOr => Val::B(zip_cols(a, b, |x, y| x.or(y))),
            Bo::Equal => Val::B(zip_cols(a, b, |x, y| x.xor(y).negate())),
            Bo::NotEqual | Bo::ExclusiveOr => Val::B(zip_cols(a, b, |x, y| x.xor(y))),
            _ => return unsupported(format!("the boolean operator {op:?}"), span),
        },
        _ => {
            return unsupported(
                format!("the operator {op:?} on mixed kinds (matrices?)"),
                span,
            )
        }
    })
}

pub(super) fn floats<R>(v: &Val<R>, span: Option<u32>) -> Res<&Vec<Vec<R>>> {
    match v {
        Val::F(c) => Ok(c),
        _ => unsupported("a float built-in on a non-float value", span),
    }
}

/// Per lane: the dot product of two vectors of 2, 3 or 4 components.
pub(super) fn lanes_dot<R: Real>(a: &[Vec<R>], b: &[Vec<R>], span: Option<u32>) -> Res<Vec<R>> {
    Ok(match (a, b) {
        ([x0, x1], [y0, y1]) => lanes::dot2(x0, x1, y0, y1),
        ([x0, x1, x2], [y0, y1, y2]) => lanes::dot3(x0, x1, x2, y0, y1, y2),
        ([x0, x1, x2, x3], [y0, y1, y2, y3]) => lanes::dot4(x0, x1, x2, x3, y0, y1, y2, y3),
        _ => return unsupported("a dot product of these operands", span),
    })
}

/// Per lane: the sum of the squares of a vector's 2, 3 or 4 components.
pub(super) fn lanes_sum_of_squares<R: Real>(a: &[Vec<R>], span: Option<u32>) -> Res<Vec<R>> {
    Ok(match a {
        [x] => lanes::sum_of_squares1(x),
        [x0, x1] => lanes::sum_of_squares2(x0, x1),
        [x0, x1, x2] => lanes::sum_of_squares3(x0, x1, x2),
        [x0, x1, x2, x3] => lanes::sum_of_squares4(x0, x1, x2, x3),
        _ => return unsupported("the length of a value of this size", span),
    })
}

pub(super) fn math<'v, R: Real>(
    fun: Mf,
    a: &'v Val<R>,
    b: Option<&'v Val<R>>,
    c: Option<&'v Val<R>>,
    span: Option<u32>,
) -> Res<Val<R>> {
    // Integer min/max/clamp/abs/reverseBits: exact.
    if let Val::I(ai, s) = a {
        let s = *s;
        let bi = match b {
            Some(Val::I(x, _)) => Some(x),
            _ => None,
        };
        let ci = match c {
            Some(Val::I(x, _)) => Some(x),
            _ => None,
        };
        return Ok(match (fun, bi, ci) {
            (Mf::Abs, _, _) => Val::I(
                ai.iter()
                    .map(|c| c.iter().map(|x| x.abs()).collect())
                    .collect(),
                s,
            ),
            // Values are kept as i64; a u32's bits reverse within its 32.
            (Mf::ReverseBits, _, _) if !s => Val::I(
                ai.iter()
                    .map(|c| {
                        c.iter()
                            .map(|&x| (x as u32).reverse_bits() as i64)
                            .collect()
                    })
                    .collect(),
                s,
            ),
            (Mf::Min, Some(b), _) => Val::I(zip_cols(ai, b, i64::min), s),
            (Mf::Max, Some(b), _) => Val::I(zip_cols(ai, b, i64::max), s),
            (Mf::Clamp, Some(b), Some(c)) => {
                let lo = zip_cols(ai, b, i64::max);
                Val::I(zip_cols(&lo, c, i64::min), s)
            }
            _ => return unsupported(format!("the integer built-in {fun:?}"), span),
        });
    }
    let a = floats(a, span)?;
    let b = match b {
        Some(v) => Some(floats(v, span)?),
        None => None,
    };
    let c = match c {
        Some(v) => Some(floats(v, span)?),
        None => None,
    };
    let un = |f: fn(R) -> R| Val::F(map_cols(a, f));
    let need = |x: Option<&'v Vec<Vec<R>>>| -> Res<&'v Vec<Vec<R>>> {
        x.map_or_else(
            || unsupported(format!("{fun:?} without its operands"), span),
            Ok,
        )
    };
    Ok(match fun {
        Mf::Abs => Val::F(each(a, lanes::abs)),
        Mf::Sqrt => Val::F(each(a, lanes::sqrt)),
        Mf::InverseSqrt => Val::F(each(a, lanes::inverse_sqrt)),
        Mf::Exp => un(R::exp),
        Mf::Exp2 => un(R::exp2),
        Mf::Log => un(R::ln),
        Mf::Log2 => un(R::log2),
        Mf::Sin => un(R::sin),
        Mf::Cos => un(R::cos),
        Mf::Tan => un(R::tan),
        Mf::Acos => un(R::acos),
        Mf::Asin => un(R::asin),
        Mf::Atan => un(R::atan),
        Mf::Floor => un(R::floor),
        Mf::Ceil => un(R::ceil),
        Mf::Round => un(R::round),
        Mf::Trunc => un(R::trunc),
        Mf::Fract => un(|x| x - x.floor()),
        Mf::Saturate => Val::F(each(a, lanes::saturate)),
        Mf::Sign => un(|x| {
            R::select(
                x.gt(R::zero()),
                R::one(),
                R::select(x.lt(R::zero()), -R::one(), R::zero()),
            )
        }),
        Mf::Radians => un(|x| x * R::wgsl_literal(std::f32::consts::PI / 180.0)),
        Mf::Degrees => un(|x| x * R::wgsl_literal(180.0 / std::f32::consts::PI)),
        Mf::Atan2 => Val::F(zip_cols(a, need(b)?, R::atan2)),
        Mf::Pow => Val::F(zip_cols(a, need(b)?, R::pow)),
        Mf::Min => Val::F(each2(a, need(b)?, lanes::min)),
        Mf::Max => Val::F(each2(a, need(b)?, lanes::max)),
        Mf::Step => Val::F(zip_cols(a, need(b)?, |edge, x| {
            R::select(x.ge(edge), R::one(), R::zero())
        })),
        Mf::Clamp => {
            let lo = each2(a, need(b)?, lanes::max);
            Val::F(each2(&lo, need(c)?, lanes::min))
        }
        Mf::Mix => Val::F(each3(a, need(b)?, need(c)?, lanes::mix)),
        Mf::Fma => {
            // WGSL's fma is inherited from e1 * e2 + e3.
            let p = each2(a, need(b)?, lanes::mul);
            Val::F(each2(&p, need(c)?, lanes::add))
        }
        Mf::SmoothStep => {
            // Inherited from t * t * (3 − 2t), t = clamp((x − low) / (high − low), 0, 1).
            Val::F(zip3_cols(a, need(b)?, need(c)?, |lo, hi, x| {
                let t = ((x - lo) / (hi - lo)).saturate();
                t * t * (R::c(3.0) - R::c(2.0) * t)
            }))
        }
        Mf::Dot => Val::F(vec![lanes_dot(a, need(b)?, span)?]),
        Mf::Length => Val::F(vec![lanes::sqrt(&lanes_sum_of_squares(a, span)?)]),
        Mf::Distance => {
            let d = each2(a, need(b)?, lanes::sub);
            Val::F(vec![lanes::sqrt(&lanes_sum_of_squares(&d, span)?)])
        }
        Mf::Normalize => {
            let len = lanes::sqrt(&lanes_sum_of_squares(a, span)?);
            Val::F(a.iter().map(|c| lanes::div(c, &len)).collect())
        }
        Mf::Cross => {
            let b = need(b)?;
            if a.len() != 3 || b.len() != 3 {
                return unsupported("a cross product of these operands", span);
            }
            let m = |i: usize, j: usize| lanes::cross_term(&a[i], &b[j], &a[j], &b[i]);
            Val::F(vec![m(1, 2), m(2, 0), m(0, 1)])
        }
        Mf::Reflect => {
            // e1 − 2 dot(e2, e1) e2
            let b = need(b)?;
            let d = vec![lanes_dot(b, a, span)?];
            Val::F(zip3_cols(a, b, &d, |e1, e2, d| e1 - R::c(2.0) * d * e2))
        }
        other => return unsupported(format!("the built-in {other:?}"), span),
    })
}

pub(super) fn cast<R: Real>(v: &Val<R>, kind: ScalarKind, span: Option<u32>) -> Res<Val<R>> {
    Ok(match (v, kind) {
        (Val::F(c), ScalarKind::Float) => Val::F(c.clone()),
        (Val::I(c, _), ScalarKind::Float) => Val::F(
            c.iter()
                .map(|col| col.iter().map(|&x| R::c(x as f64)).collect())
                .collect(),
        ),
        (Val::I(c, _), ScalarKind::Sint) => Val::I(
            c.iter()
                .map(|col| col.iter().map(|&x| wrap(x, true)).collect())
                .collect(),
            true,
        ),
        (Val::I(c, _), ScalarKind::Uint) => Val::I(
            c.iter()
                .map(|col| col.iter().map(|&x| wrap(x, false)).collect())
                .collect(),
            false,
        ),
        (Val::B(c), ScalarKind::Float) => Val::F(
            c.iter()
                .map(|col| {
                    col.iter()
                        .map(|&t| R::select(t, R::one(), R::zero()))
                        .collect()
                })
                .collect(),
        ),
        (Val::F(c), ScalarKind::Sint | ScalarKind::Uint) => {
            let signed = kind == ScalarKind::Sint;
            let mut out = Vec::new();
            for col in c {
                let mut o = Vec::with_capacity(col.len());
                for &x in col {
                    let (l, h) = (x.lo().trunc(), x.hi().trunc());
                    if l != h {
                        return unsupported(
                            "a float-to-integer conversion of an ambiguous value",
                            span,
                        );
                    }
                    let (min, max) = if signed {
                        (i32::MIN as f64, i32::MAX as f64)
                    } else {
                        (0.0, u32::MAX as f64)
                    };
                    o.push(l.clamp(min, max) as i64);
                }
                out.push(o);
            }
            Val::I(out, signed)
        }
        (Val::B(c), ScalarKind::Sint | ScalarKind::Uint) => Val::I(
            c.iter()
                .map(|col| col.iter().map(|&t| (t == Tri::True) as i64).collect())
                .collect(),
            kind == ScalarKind::Sint,
        ),
        _ => return unsupported(format!("a conversion to {kind:?}"), span),
    })
}

pub(super) fn expr_name(e: &naga::Expression) -> String {
    let s = format!("{e:?}");
    s.split([' ', '(', '{']).next().unwrap_or("?").to_string()
}

pub(super) fn stmt_name(s: &naga::Statement) -> String {
    let t = format!("{s:?}");
    t.split([' ', '(', '{']).next().unwrap_or("?").to_string()
}
