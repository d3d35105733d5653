//! Ground truth: integrals computed without the approximation under test, each with its own error
//! estimate.

pub mod albedo;
pub mod environment;
pub mod fresnel;
pub mod lights;
pub mod occlusion;
pub mod quadrature;
pub mod sampling;
