//! What accuracy costs: each real-time approximation measured against the ground truth of the
//! integral it stands for, with the time it takes. One study per kind of effect (area lights,
//! image based lighting), and a peer's bake measured the same way.

pub mod ibl;
pub mod lights;
pub mod lights_cost;
pub mod peer;
