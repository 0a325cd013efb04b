//! The PiDR measurement model: z = (p, v, eta) from the network, H = [I 0 0 0 0; 0 I 0 0 0;
//! 0 0 H_eta 0 0] in the baselines state order (POS, VEL, ATT, BA, BG; the paper orders the
//! biases b_g, b_a, which does not change H since both bias blocks of H are zero), with any
//! subset of the three blocks.
//!
//! The full 9-row measurement is linearised by [`baselines::ekf::PvaMeasurement`] (innovation
//! predicted minus measured, every Euler difference wrapped to (-pi, pi], attitude block
//! [`baselines::ekf::h_eta`] at the nominal attitude); [`PidrFix`] keeps the configured rows.
//!
//! The matrices are built from the baselines state aliases ([`ErrorMatrix`], [`ErrorVector`])
//! because nalgebra is only a dev-dependency of this crate (see the report to the lead).

use super::config::MeasurementBlocks;
use baselines::ekf::{
    ErrorMatrix, ErrorStateEkf, ErrorVector, Measurement, MeasurementModel, Nominal,
    PvaMeasurement, UpdateOutcome,
};
use nav::validate::InvalidParameter;
use nav::PoseSample;

/// A PiDR fix of dimension `M` (3, 6 or 9): the full measurement and the rows of z it keeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidrFix<const M: usize> {
    /// The full (p, v, eta) measurement with its diagonal 9x9 R.
    pub full: PvaMeasurement,
    /// Rows of z = (p, v, eta) kept, in order.
    pub rows: [usize; M],
}

/// The full measurement of the pose `z` with R = diag(`r_diag`) and the paper's H_eta.
pub fn pva_measurement(z: &PoseSample, r_diag: &[f64; 9]) -> PvaMeasurement {
    let mut r = ErrorMatrix::zeros().fixed_view::<9, 9>(0, 0).into_owned();
    for (i, v) in r_diag.iter().enumerate() {
        r[(i, i)] = *v;
    }
    PvaMeasurement {
        p_n: z.p_n,
        v_n: z.v_n,
        euler: z.euler(),
        r,
        attitude_map: None,
    }
}

impl<const M: usize> MeasurementModel<M> for PidrFix<M> {
    fn name(&self) -> &'static str {
        "pidr"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<M> {
        let full = self.full.linearize(nominal);
        // M <= 9 < 15, so these views exist; they only provide zeroed M-sized matrices
        let mut innovation = ErrorVector::zeros().fixed_rows::<M>(0).into_owned();
        let mut h = ErrorMatrix::zeros().fixed_rows::<M>(0).into_owned();
        let mut r = ErrorMatrix::zeros().fixed_view::<M, M>(0, 0).into_owned();
        for (i, &ri) in self.rows.iter().enumerate() {
            innovation[i] = full.innovation[ri];
            h.row_mut(i).copy_from(&full.h.row(ri));
            for (j, &rj) in self.rows.iter().enumerate() {
                r[(i, j)] = full.r[(ri, rj)];
            }
        }
        Measurement { innovation, h, r }
    }
}

fn fix<const M: usize>(full: PvaMeasurement, rows: &[usize]) -> Option<PidrFix<M>> {
    Some(PidrFix {
        full,
        rows: rows.try_into().ok()?,
    })
}

/// Updates `ekf` with the fix `z` (blocks as configured, R = diag(`r_diag`), no gate) and
/// returns the outcome with the fix dimension.
///
/// # Errors
/// [`baselines::Error::NotPositiveDefinite`] from the update; an empty block set is
/// [`baselines::Error::InvalidParameter`] (the validated config never has one).
pub fn update_with_fix(
    ekf: &mut ErrorStateEkf,
    z: &PoseSample,
    r_diag: &[f64; 9],
    blocks: MeasurementBlocks,
) -> baselines::Result<(UpdateOutcome, usize)> {
    let full = pva_measurement(z, r_diag);
    let rows = blocks.rows();
    let outcome = match rows.len() {
        3 => fix::<3>(full, &rows).map(|f| ekf.update(&f, None)),
        6 => fix::<6>(full, &rows).map(|f| ekf.update(&f, None)),
        9 => fix::<9>(full, &rows).map(|f| ekf.update(&f, None)),
        _ => None,
    };
    match outcome {
        Some(o) => Ok((o?, rows.len())),
        None => Err(baselines::Error::InvalidParameter(InvalidParameter::new(
            "pidr-ekf.use_position/use_velocity/use_attitude",
            format!("{} rows", rows.len()),
            "at least one measurement block",
        ))),
    }
}
