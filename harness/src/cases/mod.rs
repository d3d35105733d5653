//! Cases: physical parameter sets ([`Phys`]), what a kernel reads of one (the surface's part,
//! [`Surface`], and the light's, [`Light`], each computed only where read), the distributions
//! random cases are drawn from, and the hard-case catalog.
#![allow(non_snake_case)]

mod catalog;
mod directions;
mod distributions;
mod light;
mod phys;
mod surface;

pub use catalog::{catalog, light_catalog};
pub use directions::{frame, sin_cos};
pub use distributions::{
    batch, phys, phys_from, phys_parts, polar, roughness, sample, unit, Mix, Part,
};
pub use light::{Light, Orientation, Spot};
pub use phys::{LightPhys, Phys};
pub use surface::Surface;
