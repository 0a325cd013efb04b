//! The trait every navigation method implements, and the check of its IMU input.

use crate::imu::ImuSample;
use crate::pose::{PoseSample, Trajectory};
use crate::Result;

/// Anything that turns an IMU stream plus an initial state into a navigation solution.
///
/// Implementations return one [`PoseSample`] per IMU epoch, with the same time stamps as
/// `imu`. Methods that have no solution between their own epochs (MoRPI) hold their last
/// solution and say so in their documentation.
pub trait Navigator {
    /// Short method name used in tables and figures.
    fn name(&self) -> &str;

    /// Navigates through `imu`, starting from `initial` (taken at `imu[0].t`).
    ///
    /// # Errors
    /// Empty or non-monotonic input, non-finite states, or a method-specific failure
    /// ([`crate::Error::Method`]).
    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> Result<Trajectory>;

    /// [`Navigator::navigate`], then [`crate::plausibility::check_solution`]: what the suite
    /// runs, so that a blown-up solution is an error instead of a number.
    ///
    /// # Errors
    /// As [`Navigator::navigate`], and [`crate::Error::Implausible`].
    fn navigate_checked(&mut self, imu: &[ImuSample], initial: &PoseSample) -> Result<Trajectory> {
        let solution = self.navigate(imu, initial)?;
        crate::plausibility::check_solution(imu, initial, &solution)?;
        Ok(solution)
    }
}

/// Checks that an IMU stream is non-empty, finite and strictly increasing in time.
///
/// # Errors
/// [`crate::Error::EmptyInput`], [`crate::Error::NonFinite`] or
/// [`crate::Error::NonMonotonicTime`] naming the first bad sample.
pub fn validate_imu(imu: &[ImuSample]) -> Result<()> {
    if imu.is_empty() {
        return Err(crate::Error::EmptyInput {
            what: "IMU stream".into(),
        });
    }
    for (i, s) in imu.iter().enumerate() {
        if !(s.t.is_finite() && s.f_b.is_finite() && s.w_b.is_finite()) {
            return Err(crate::Error::NonFinite {
                what: format!("IMU sample {i}"),
                t: s.t,
            });
        }
        if i > 0 && s.t <= imu[i - 1].t {
            return Err(crate::Error::NonMonotonicTime {
                index: i,
                t: s.t,
                previous: imu[i - 1].t,
            });
        }
    }
    Ok(())
}
