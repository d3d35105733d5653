//! Fresnel's equations for a conductor: the exact reflectance of a smooth metal with complex index
//! of refraction η = n + ik, against which Schlick's and Hoffman's approximations are measured.

/// The unpolarized reflectance at incidence cos θ from a dielectric of index 1 into n + ik: the
/// mean of the s and p reflectances (Born & Wolf, "Principles of Optics", §14.2, in the form of
/// Lagarde's "Memo on Fresnel equations", 2013). With a² + b² = √((n² − k² − sin²θ)² + 4n²k²)
/// and a = √((a² + b² + n² − k² − sin²θ)/2):
/// Rs = (a² + b² − 2a cos θ + cos²θ) / (a² + b² + 2a cos θ + cos²θ) and
/// Rp = Rs (cos²θ (a² + b²) − 2a cos θ sin²θ + sin⁴θ) / (cos²θ (a² + b²) + 2a cos θ sin²θ + sin⁴θ).
pub fn conductor_reflectance(cos_theta: f64, n: f64, k: f64) -> f64 {
    let c2 = cos_theta * cos_theta;
    let s2 = 1.0 - c2;
    let t0 = n * n - k * k - s2;
    let a2b2 = (t0 * t0 + 4.0 * n * n * k * k).sqrt();
    let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
    let t1 = a2b2 + c2;
    let t2 = 2.0 * a * cos_theta;
    let rs = (t1 - t2) / (t1 + t2);
    let t3 = c2 * a2b2 + s2 * s2;
    let t4 = t2 * s2;
    let rp = rs * (t3 - t4) / (t3 + t4);
    0.5 * (rs + rp)
}

/// Complex indices of refraction at 0.70, 0.55 and 0.45 µm (red, green, blue) from
/// refractiveindex.info's "3D" shelf of selected data, as Chaos's Corona documentation ("How to
/// use Complex IOR in the Corona Physical Material") quotes them: (name, [n; 3], [k; 3]).
pub const METALS: [(&str, [f64; 3], [f64; 3]); 3] = [
    ("copper", [0.212, 0.676, 1.31], [4.1, 2.624, 2.29]),
    ("silver", [0.167, 0.145, 0.135], [4.28, 3.19, 2.38]),
    ("gold", [0.169, 0.421, 1.373], [3.88, 2.343, 1.770]),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// At normal incidence the reflectance is ((n − 1)² + k²) / ((n + 1)² + k²); at grazing it is
    /// 1; with k = 0 it is a dielectric's, from Fresnel's s and p amplitudes written directly.
    #[test]
    fn the_conductor_reflectance_has_its_limits() {
        for &(n, k) in &[(0.2, 3.0), (1.5, 0.0), (1.31, 2.29), (2.4, 0.5)] {
            let normal = ((n - 1.0) * (n - 1.0) + k * k) / ((n + 1.0) * (n + 1.0) + k * k);
            assert!(
                (conductor_reflectance(1.0, n, k) - normal).abs() < 1e-14,
                "{n} {k}"
            );
            assert!(
                (conductor_reflectance(0.0, n, k) - 1.0).abs() < 1e-14,
                "{n} {k}"
            );
        }
        for &n in &[1.33, 1.5, 2.4] {
            for k in 0..=20 {
                let ci = k as f64 / 20.0;
                let si = (1.0 - ci * ci).sqrt();
                let ct = (1.0 - si * si / (n * n)).sqrt();
                let rs = ((ci - n * ct) / (ci + n * ct)).powi(2);
                let rp = ((ct - n * ci) / (ct + n * ci)).powi(2);
                let r = conductor_reflectance(ci, n, 0.0);
                assert!(
                    (r - 0.5 * (rs + rp)).abs() < 1e-12,
                    "n = {n}, cos = {ci}: {r}"
                );
            }
        }
    }
}
