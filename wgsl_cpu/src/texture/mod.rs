//! Textures as a Vulkan device filters them: cube maps with their mip chains, 2D tables, and the
//! enclosure of a fetch over a box of coordinates.

pub mod cubemap;
pub(crate) mod enclosure;
pub mod texture2d;
