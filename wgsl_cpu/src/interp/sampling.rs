//! Texture arguments: which texture an expression names.

use super::error::{unsupported, Res};
use super::machine::{Frame, Interp};
use super::val::*;
use crate::texture::enclosure::{sample_cube, sample_plane};
use crate::Real;
use naga::{Expression as E, Function, Handle};

impl<'m> Interp<'m> {
    /// The texture a texture expression names.
    pub(super) fn texture_of<'r, R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<'r, R>,
        image: Handle<naga::Expression>,
        n: usize,
        span: Option<u32>,
    ) -> Res<Texture<'r>> {
        let v = self.eval(f, fr, image, n)?;
        let bound = match &*v {
            Val::Cube(k) => fr
                .res
                .and_then(|r| r.cubes.get(*k).copied())
                .map(Texture::Cube),
            Val::Plane(k) => fr
                .res
                .and_then(|r| r.planes.get(*k).copied())
                .map(Texture::Plane),
            _ => {
                return unsupported(
                    "a texture that is not a texture_cube<f32> or texture_2d<f32> argument",
                    span,
                )
            }
        };
        match bound {
            Some(t) => Ok(t),
            None => unsupported(
                "a texture argument with nothing bound to it (interpret_with / call_with take \
                 the resources)",
                span,
            ),
        }
    }

    /// `textureSampleLevel` (and `textureSample` at lod 0) on a cube or 2D texture argument
    /// with the trilinear sampler: `texture::enclosure` gives each scalar's reading.
    pub(super) fn image_sample<'r, R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<'r, R>,
        e: &E,
        n: usize,
        span: Option<u32>,
    ) -> Res<Val<R>> {
        let E::ImageSample {
            image,
            sampler,
            gather,
            coordinate,
            array_index,
            offset,
            level,
            depth_ref,
            clamp_to_edge,
        } = e
        else {
            return unsupported("an image sample of another shape", span);
        };
        let lod = match level {
            naga::SampleLevel::Exact(l) => Some(*l),
            naga::SampleLevel::Zero => None,
            other => {
                return unsupported(
                    format!(
                        "texture sampling with level {} (only textureSampleLevel)",
                        format!("{other:?}")
                            .split([' ', '(', '{'])
                            .next()
                            .unwrap_or("?")
                    ),
                    span,
                )
            }
        };
        if gather.is_some()
            || array_index.is_some()
            || offset.is_some()
            || depth_ref.is_some()
            || *clamp_to_edge
        {
            return unsupported(
                "texture gathers, arrays, offsets, depth comparisons or clamp-to-edge \
                 sampling",
                span,
            );
        }
        let texture = self.texture_of(f, fr, *image, n, span)?;
        let s = self.eval(f, fr, *sampler, n)?;
        if !matches!(&*s, Val::Sampler(Filter::Trilinear)) {
            return unsupported("sampling with a sampler that is not an argument", span);
        }
        let d = self.eval(f, fr, *coordinate, n)?;
        let Val::F(d) = &*d else {
            return unsupported("a non-float texture coordinate", span);
        };
        let lod = match lod {
            Some(l) => match &*self.eval(f, fr, l, n)? {
                Val::F(c) => c[0].clone(),
                Val::I(c, _) => c[0].iter().map(|&x| R::c(x as f64)).collect(),
                _ => return unsupported("a level of detail of this kind", span),
            },
            None => vec![R::zero(); n],
        };
        let precision = fr.res.map(|r| r.filter_precision).unwrap_or((0, 0));
        Ok(Val::F(match texture {
            Texture::Cube(cube) => sample_cube(cube, d, &lod, precision),
            // one level: every lod reads level 0 (Vulkan clamps it to the chain)
            Texture::Plane(t) => sample_plane(t, d, precision),
        }))
    }

    /// `textureDimensions` and `textureNumLevels`.
    pub(super) fn image_query<'r, R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<'r, R>,
        image: Handle<naga::Expression>,
        query: &naga::ImageQuery,
        n: usize,
        span: Option<u32>,
    ) -> Res<Val<R>> {
        let texture = self.texture_of(f, fr, image, n, span)?;
        // A table's (width, height) and its one level; a cube's chain.
        let levels: Vec<(i64, i64)> = match texture {
            Texture::Cube(c) => c
                .levels
                .iter()
                .map(|l| (l.width as i64, l.width as i64))
                .collect(),
            Texture::Plane(t) => vec![(t.width as i64, t.height as i64)],
        };
        Ok(match query {
            naga::ImageQuery::Size { level } => {
                let sizes: Vec<(i64, i64)> = match level {
                    None => vec![levels[0]; n],
                    Some(l) => {
                        let Val::I(l, _) = &*self.eval(f, fr, *l, n)? else {
                            return unsupported("a non-integer texture level", span);
                        };
                        let mut v = Vec::with_capacity(n);
                        for &k in &l[0] {
                            // WGSL: a level outside the chain gives an indeterminate
                            // value, which an integer cannot carry.
                            if !(0..levels.len() as i64).contains(&k) {
                                return unsupported(
                                    "textureDimensions of a level outside the chain",
                                    span,
                                );
                            }
                            v.push(levels[k as usize]);
                        }
                        v
                    }
                };
                let (widths, heights) = sizes.into_iter().unzip();
                Val::I(vec![widths, heights], false)
            }
            naga::ImageQuery::NumLevels => Val::I(vec![vec![levels.len() as i64; n]], false),
            other => return unsupported(format!("the image query {other:?}"), span),
        })
    }
}
