//! The second-order terms of a body-frame velocity measurement (the NHC, a learned forward
//! speed or body velocity): what the first-order H drops, carried as the Gaussian
//! second-order filter carries it (Bar-Shalom, Li and Kirubarajan 2001, section 10.3.2).
//!
//! # Legend
//!
//! | symbol | meaning |
//! |---|---|
//! | x | the error state's velocity and attitude part, (dv, psi), estimate minus truth |
//! | C | C_n^b of the estimate; c_i its row `i` (a navigation-frame vector) |
//! | v | the estimate's velocity v^n [m/s] |
//! | y_i | row i of the innovation, h(estimate) - h(truth) with no noise |
//! | Q_i | the Hessian of y_i in x (6 x 6) |
//! | P_x | the block of P over x |
//!
//! With C_n^b,true = C exp([psi x]) and v_true = v - dv (the error convention of
//! [`super::state`]), the body velocity of the truth is C exp([psi x]) (v - dv), so to second
//! order
//!
//! y_i = c_i . (dv - psi x v) + c_i . (psi x dv) - (1/2) c_i . (psi x (psi x v))
//!
//! The first bracket is H. The rest is (1/2) x^T Q_i x with
//!
//! Q_i = [[0, [c_i x]], [[c_i x]^T, (c_i . v) I - (c_i v^T + v c_i^T) / 2]].
//!
//! The bilinear block is the product of a velocity error and an attitude error: on a ground
//! vehicle whose forward speed nothing observes (an error of tenths of m/s) and whose heading
//! the NHC does not observe (degrees), it is millimetres to centimetres per second, as large
//! as or larger than the NHC's own noise. For a Gaussian x of covariance P_x the term has
//! mean (1/2) tr(Q_i P_x) and covariance (1/2) tr(Q_i P_x Q_j P_x); the second-order filter
//! subtracts the mean from the innovation and adds the covariance to R. The update is then a
//! Kalman update with that R, so its Joseph form is the filter's own.

use super::measurement::Measurement;
use super::state::{ErrorMatrix, Nominal, ATT, VEL};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// A Hessian over (dv, psi).
pub type Hessian = SMatrix<f64, 6, 6>;

/// Q_i of body-velocity row `axis` (0 forward, 1 right, 2 down) at `nominal`.
pub fn body_velocity_hessian(nominal: &Nominal, axis: usize) -> Hessian {
    let c_n_b = nominal.c_b_n().matrix().transpose();
    let c: Vector3<f64> = c_n_b.row(axis).transpose();
    let v = nominal.v_n().vector();
    let cross = c.cross_matrix();
    let psi_psi = Matrix3::identity() * c.dot(&v) - (c * v.transpose() + v * c.transpose()) * 0.5;
    let mut q = Hessian::zeros();
    q.fixed_view_mut::<3, 3>(0, 3).copy_from(&cross);
    q.fixed_view_mut::<3, 3>(3, 0).copy_from(&cross.transpose());
    q.fixed_view_mut::<3, 3>(3, 3).copy_from(&psi_psi);
    q
}

/// The Hessians of the body-velocity rows `axes`, in that order.
pub fn body_velocity_hessians<const M: usize>(nominal: &Nominal, axes: [usize; M]) -> [Hessian; M] {
    axes.map(|a| body_velocity_hessian(nominal, a))
}

/// The block of `p` over (dv, psi).
fn velocity_attitude_block(p: &ErrorMatrix) -> Hessian {
    let mut b = Hessian::zeros();
    for (i, &ri) in [VEL, ATT].iter().enumerate() {
        for (j, &cj) in [VEL, ATT].iter().enumerate() {
            b.fixed_view_mut::<3, 3>(3 * i, 3 * j)
                .copy_from(&p.fixed_view::<3, 3>(ri, cj));
        }
    }
    b
}

/// `m` with its second-order terms under covariance `p`: the innovation less their mean
/// (1/2) tr(Q_i P_x), R plus their covariance (1/2) tr(Q_i P_x Q_j P_x).
pub fn with_second_order<const M: usize>(
    m: &Measurement<M>,
    hessians: &[Hessian; M],
    p: &ErrorMatrix,
) -> Measurement<M> {
    let px = velocity_attitude_block(p);
    let qp: [Hessian; M] = std::array::from_fn(|i| hessians[i] * px);
    let mut out = *m;
    for i in 0..M {
        out.innovation[i] -= 0.5 * qp[i].trace();
        for j in 0..M {
            out.r[(i, j)] += 0.5 * (qp[i] * qp[j]).trace();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ekf::measurement::tests::nominal;
    use crate::ekf::measurement::{BodyVelocity, MeasurementModel};
    use crate::ekf::state::{ErrorVector, N};

    /// The exact innovation of a body velocity measured without noise at the truth that
    /// `estimate` is wrong by `dx`, against H dx and H dx + (1/2) x^T Q x: the first-order
    /// residual shrinks as the square of the error, the second-order one as its cube.
    #[test]
    fn the_hessian_carries_the_innovation_to_second_order() {
        let estimate = nominal();
        let mut dx = ErrorVector::zeros();
        for (i, d) in [0.3, -0.2, 0.05, 0.02, -0.03, 0.15].iter().enumerate() {
            dx[VEL + i] = *d;
        }
        let mut first = Vec::new();
        let mut second = Vec::new();
        for scale in [1.0, 0.5, 0.25] {
            let dxs = dx * scale;
            let mut truth = estimate;
            truth.correct(&dxs);
            let v_true = truth.c_b_n().matrix().transpose() * truth.v_n().vector();
            let m = BodyVelocity {
                v_b: v_true,
                r: Matrix3::identity(),
            }
            .linearize(&estimate);
            let x = SMatrix::<f64, 6, 1>::from_iterator(
                (0..3)
                    .map(|i| dxs[VEL + i])
                    .chain((0..3).map(|i| dxs[ATT + i])),
            );
            let q = body_velocity_hessians(&estimate, [0, 1, 2]);
            let lin = m.h * dxs;
            let quad = Vector3::from_iterator(q.iter().map(|q| 0.5 * (x.transpose() * q * x)[0]));
            first.push((m.innovation - lin).norm());
            second.push((m.innovation - lin - quad).norm());
        }
        for k in 0..2 {
            let r1 = first[k] / first[k + 1];
            let r2 = second[k] / second[k + 1];
            assert!(
                (3.5..4.5).contains(&r1),
                "first-order residual ratio {r1}: {first:?}"
            );
            assert!(
                (7.0..9.0).contains(&r2),
                "second-order residual ratio {r2}: {second:?}"
            );
        }
        assert!(second[2] < 0.03 * first[2], "{first:?} {second:?}");
    }

    /// The mean and covariance the update adds, against the sample moments of
    /// (1/2) x^T Q x over Gaussian draws of x with covariance P.
    #[test]
    fn the_added_mean_and_covariance_are_the_moments_of_the_quadratic_term() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, StandardNormal};
        let estimate = nominal();
        let mut p = ErrorMatrix::identity() * 1e-4;
        // a correlated velocity-attitude block
        let a = Hessian::from_fn(|i, j| 0.02 * ((i * 7 + j * 3) % 5) as f64 - 0.04);
        let px = a * a.transpose() + Hessian::identity() * 0.01;
        for (i, &ri) in [VEL, ATT].iter().enumerate() {
            for (j, &cj) in [VEL, ATT].iter().enumerate() {
                p.fixed_view_mut::<3, 3>(ri, cj)
                    .copy_from(&px.fixed_view::<3, 3>(3 * i, 3 * j));
            }
        }
        let q = body_velocity_hessians(&estimate, [1, 2]);
        let zero = Measurement::<2> {
            innovation: nalgebra::Vector2::zeros(),
            h: SMatrix::<f64, 2, N>::zeros(),
            r: nalgebra::Matrix2::zeros(),
        };
        let m = with_second_order(&zero, &q, &p);
        let l = px.cholesky().unwrap().l();
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let n = 200_000;
        let mut mean = nalgebra::Vector2::<f64>::zeros();
        let mut sq = nalgebra::Matrix2::<f64>::zeros();
        for _ in 0..n {
            let z = SMatrix::<f64, 6, 1>::from_fn(|_, _| StandardNormal.sample(&mut rng));
            let x = l * z;
            let y = nalgebra::Vector2::new(
                0.5 * (x.transpose() * q[0] * x)[0],
                0.5 * (x.transpose() * q[1] * x)[0],
            );
            mean += y;
            sq += y * y.transpose();
        }
        mean /= n as f64;
        let cov = sq / n as f64 - mean * mean.transpose();
        for i in 0..2 {
            // the innovation is lowered by the mean
            assert!((-m.innovation[i] - mean[i]).abs() < 0.02 * cov[(i, i)].sqrt() * 3.0 + 1e-12);
            for j in 0..2 {
                let tol = 0.03 * (cov[(i, i)] * cov[(j, j)]).sqrt();
                assert!(
                    (m.r[(i, j)] - cov[(i, j)]).abs() < tol,
                    "{i}{j}: {} vs {}",
                    m.r[(i, j)],
                    cov[(i, j)]
                );
            }
        }
    }
}
