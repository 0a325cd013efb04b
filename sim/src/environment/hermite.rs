//! The quintic Hermite interpolant of one grid cell: the polynomial of degree 5 that takes a
//! given value, first and second derivative at both ends.
//!
//! | symbol | meaning |
//! |---|---|
//! | h | cell length \[s\] |
//! | s | position in the cell, (t - t_0) / h, in [0, 1] |
//! | f_0, f_1 | value at s = 0 and s = 1 |
//! | d_0, d_1 | first derivative with respect to s, h f'(t) |
//! | c_0, c_1 | second derivative with respect to s, h^2 f''(t) |
//!
//! `p(s) = f_0 + d_0 s + c_0 s^2 / 2 + a_3 s^3 + a_4 s^4 + a_5 s^5` with
//! `a_3 = 10 D - 6 d_0 - 4 d_1 - (3 c_0 - c_1) / 2`, `a_4 = -15 D + 8 d_0 + 7 d_1 + (3 c_0 - 2 c_1) / 2`,
//! `a_5 = 6 D - 3 d_0 - 3 d_1 - (c_0 - c_1) / 2`, D = f_1 - f_0. Cells that share an end share
//! its three numbers, so the piecewise interpolant has a continuous value, first and second
//! derivative; its derivatives of order three and above jump at the cell ends. For f with a
//! bounded sixth derivative the error is `f(t) - p(s) = -f^(6)(xi) (s (1 - s))^3 h^6 / 720` for
//! some xi in the cell, at most `h^6 max |f^(6)| / 46 080` (at mid-cell).

/// One cell: the coefficients a_0..a_5 of p(s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quintic([f64; 6]);

impl Quintic {
    /// The zero polynomial.
    pub const ZERO: Self = Self([0.0; 6]);

    /// The cell of length `h` \[s\] between the jets `start` and `end`, each the value and
    /// its first two time derivatives.
    pub fn between(start: [f64; 3], end: [f64; 3], h: f64) -> Self {
        let (f0, d0, c0) = (start[0], start[1] * h, start[2] * h * h);
        let (f1, d1, c1) = (end[0], end[1] * h, end[2] * h * h);
        let d = f1 - f0;
        Self([
            f0,
            d0,
            0.5 * c0,
            10.0 * d - 6.0 * d0 - 4.0 * d1 - 0.5 * (3.0 * c0 - c1),
            -15.0 * d + 8.0 * d0 + 7.0 * d1 + 0.5 * (3.0 * c0 - 2.0 * c1),
            6.0 * d - 3.0 * d0 - 3.0 * d1 - 0.5 * (c0 - c1),
        ])
    }

    /// The value and its first two time derivatives at `s` in a cell whose inverse length
    /// is `inv_h` \[1/s\].
    #[inline]
    pub fn jet(&self, s: f64, inv_h: f64) -> [f64; 3] {
        let [a0, a1, a2, a3, a4, a5] = self.0;
        let p = ((((a5 * s + a4) * s + a3) * s + a2) * s + a1) * s + a0;
        let p1 = (((5.0 * a5 * s + 4.0 * a4) * s + 3.0 * a3) * s + 2.0 * a2) * s + a1;
        let p2 = ((20.0 * a5 * s + 12.0 * a4) * s + 6.0 * a3) * s + 2.0 * a2;
        [p, p1 * inv_h, p2 * (inv_h * inv_h)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quintic polynomial is its own interpolant, value and derivatives to rounding.
    #[test]
    fn a_quintic_is_reproduced_with_its_derivatives() {
        let c = [0.3, -1.2, 0.7, 2.1, -0.9, 0.45];
        let jet = |t: f64| {
            let mut out = [0.0; 3];
            for (n, a) in c.iter().enumerate() {
                let n = n as i32;
                out[0] += a * t.powi(n);
                out[1] += if n >= 1 {
                    a * n as f64 * t.powi(n - 1)
                } else {
                    0.0
                };
                out[2] += if n >= 2 {
                    a * (n * (n - 1)) as f64 * t.powi(n - 2)
                } else {
                    0.0
                };
            }
            out
        };
        let (t0, h) = (1.5, 0.4);
        let q = Quintic::between(jet(t0), jet(t0 + h), h);
        for i in 0..=20 {
            let s = i as f64 / 20.0;
            let (got, want) = (q.jet(s, 1.0 / h), jet(t0 + s * h));
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 1e-12 * (1.0 + want[k].abs()),
                    "s = {s}, order {k}: {} vs {}",
                    got[k],
                    want[k]
                );
            }
        }
    }

    /// For cos: the error at mid-cell is the leading term -f^(6) h^6 / 46 080 (f^(6) = -cos),
    /// about 3e-7 for h = 0.5, to 1 %; a wrong coefficient leaves an error of order h^3.
    #[test]
    fn the_error_at_mid_cell_is_the_leading_term_of_the_error_formula() {
        let h = 0.5;
        let f = |t: f64| [t.cos(), -t.sin(), -t.cos()];
        for &t0 in &[0.0, 0.7, 2.0] {
            let q = Quintic::between(f(t0), f(t0 + h), h);
            let tm = t0 + 0.5 * h;
            let err = tm.cos() - q.jet(0.5, 1.0 / h)[0];
            let lead = tm.cos() * h.powi(6) / 46_080.0;
            assert!(
                (err / lead - 1.0).abs() < 0.01,
                "t0 = {t0}: {err:e} vs {lead:e}"
            );
        }
    }
}
