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

/// One cell of `L` interpolated lanes: the coefficients of p(s), of dp/dt and of d2p/dt2 as
/// polynomials in s (the derivatives' scaled by n / h and n (n - 1) / h^2), lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quintic<const L: usize> {
    p: [[f64; L]; 6],
    d1: [[f64; L]; 5],
    d2: [[f64; L]; 4],
}

impl<const L: usize> Quintic<L> {
    /// The zero polynomial.
    pub const ZERO: Self = Self {
        p: [[0.0; L]; 6],
        d1: [[0.0; L]; 5],
        d2: [[0.0; L]; 4],
    };

    /// The cell of length `h` \[s\] between the jets `start` and `end` of each lane, each the
    /// value and its first two time derivatives.
    pub fn between(start: &[[f64; 3]; L], end: &[[f64; 3]; L], h: f64) -> Self {
        let mut q = Self::ZERO;
        let inv_h = 1.0 / h;
        for l in 0..L {
            let a = coefficients(start[l], end[l], h);
            for (n, &an) in a.iter().enumerate() {
                q.p[n][l] = an;
                if n >= 1 {
                    q.d1[n - 1][l] = an * n as f64 * inv_h;
                }
                if n >= 2 {
                    q.d2[n - 2][l] = an * (n * (n - 1)) as f64 * (inv_h * inv_h);
                }
            }
        }
        q
    }

    /// The value, first and second time derivative at `s`, each for every lane (by the powers
    /// of s, whose products are independent, rather than Horner's chain).
    #[inline(always)]
    pub fn jet(&self, s: f64) -> [[f64; L]; 3] {
        let s2 = s * s;
        let s3 = s2 * s;
        let (s4, s5) = (s2 * s2, s2 * s3);
        let (p, d1, d2) = (&self.p, &self.d1, &self.d2);
        let mut out = [[0.0; L]; 3];
        for l in 0..L {
            out[0][l] = (p[0][l] + p[1][l] * s)
                + (p[2][l] * s2 + p[3][l] * s3)
                + (p[4][l] * s4 + p[5][l] * s5);
            out[1][l] = (d1[0][l] + d1[1][l] * s) + (d1[2][l] * s2 + d1[3][l] * s3) + d1[4][l] * s4;
            out[2][l] = (d2[0][l] + d2[1][l] * s) + (d2[2][l] * s2 + d2[3][l] * s3);
        }
        out
    }
}

/// The coefficients a_0..a_5 of p(s) on a cell of length `h` between two jets (module doc).
fn coefficients(start: [f64; 3], end: [f64; 3], h: f64) -> [f64; 6] {
    let (f0, d0, c0) = (start[0], start[1] * h, start[2] * h * h);
    let (f1, d1, c1) = (end[0], end[1] * h, end[2] * h * h);
    let d = f1 - f0;
    [
        f0,
        d0,
        0.5 * c0,
        10.0 * d - 6.0 * d0 - 4.0 * d1 - 0.5 * (3.0 * c0 - c1),
        -15.0 * d + 8.0 * d0 + 7.0 * d1 + 0.5 * (3.0 * c0 - 2.0 * c1),
        6.0 * d - 3.0 * d0 - 3.0 * d1 - 0.5 * (c0 - c1),
    ]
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
        let q = Quintic::<1>::between(&[jet(t0)], &[jet(t0 + h)], h);
        for i in 0..=20 {
            let s = i as f64 / 20.0;
            let (got, want) = (q.jet(s).map(|o| o[0]), jet(t0 + s * h));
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
            let q = Quintic::<1>::between(&[f(t0)], &[f(t0 + h)], h);
            let tm = t0 + 0.5 * h;
            let err = tm.cos() - q.jet(0.5)[0][0];
            let lead = tm.cos() * h.powi(6) / 46_080.0;
            assert!(
                (err / lead - 1.0).abs() < 0.01,
                "t0 = {t0}: {err:e} vs {lead:e}"
            );
        }
    }
}
