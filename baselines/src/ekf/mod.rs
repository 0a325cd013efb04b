//! Aided error-state (indirect, closed-loop) extended Kalman filter with 15 states, propagated
//! on the 3D strapdown mechanization (full WGS-84 or flat) and updated by pluggable
//! measurement models.
//!
//! # Legend
//!
//! | symbol | meaning | here |
//! |---|---|---|
//! | x | error state: estimate minus truth, 15 x 1 | [`ErrorVector`] |
//! | F | continuous-time system matrix, dx/dt = F x + G w | [`propagation::system_matrix`] |
//! | Phi | discrete transition over dt, I + F dt (+ (F dt)^2 / 2) | [`propagation::transition`] |
//! | Q | discrete process noise from the IMU noise densities and bias instability | [`propagation::process_noise`] |
//! | H | measurement Jacobian with respect to x, M x 15 | [`Measurement::h`] |
//! | R | measurement noise covariance, M x M | [`Measurement::r`] |
//! | y | innovation h(x_nominal) - z (predicted minus measured) | [`Measurement::innovation`] |
//! | S | innovation covariance H P H^T + R | |
//! | P | error covariance, 15 x 15 | [`ErrorStateEkf::covariance`] |
//! | K | Kalman gain P H^T S^-1 | |
//!
//! Update: x = K y, P = (I - K H) P (I - K H)^T + K R K^T (Joseph form), symmetrised; the
//! nominal state is then corrected by x and x is reset to zero. A P or S without a Cholesky
//! factor is [`crate::Error::NotPositiveDefinite`] with the time.
//!
//! # The observability constraint
//!
//! With body-frame velocities and the NHC as its only updates, a filter cannot observe the
//! absolute heading: turning the whole solution about the vertical by a small angle moves the
//! error state along n(v) = (psi = e_D, velocity error = e_D x v) and changes nothing any of
//! those measurements sees. The linearised EKF nevertheless gains information along n, because
//! every update moves the estimate and the next step's Phi is evaluated at the moved estimate:
//! the direction the last H was blind to is not the one Phi carries forward (Huang, Mourikis
//! and Roumeliotis, *Observability-based rules for designing consistent EKF SLAM estimators*,
//! IJRR 29, 2010). Its yaw sigma then shrinks while the yaw error grows (docs/physics.md
//! section 5). With `observability_constrained` ([`FilterSpec`]) the filter applies the
//! observability-constrained EKF of Hesch et al. (*Consistency analysis and improvement of
//! vision-aided inertial navigation*, IEEE T-RO 30, 2014, eqs. 25 and 30) to this one
//! direction: each step's Phi maps n at the last linearisation velocity v_ref onto n at the
//! step's end, and each H is projected off n(v_ref). A filter with absolute position or
//! navigation-frame velocity fixes observes the heading and leaves the constraint off.
//!
//! # State (index blocks in [`state`])
//!
//! | block | states | quantity |
//! |---|---|---|
//! | [`POS`] | 0..3 | position error north, east, down \[m\] |
//! | [`VEL`] | 3..6 | velocity error NED [m/s] |
//! | [`ATT`] | 6..9 | attitude error psi, navigation frame \[rad\] |
//! | [`BA`] | 9..12 | accelerometer bias error [m/s^2] |
//! | [`BG`] | 12..15 | gyro bias error [rad/s] |
//!
//! Every error is estimate minus truth. The attitude error convention is
//! **C_est = exp([psi x]) C_true**, i.e. C_true = (I - [psi x]) C_est to first order; the
//! correction is C <- exp(-[psi x]) C ([`nav::Rotation::rotated_target`]). The Euler-angle
//! error map [`h_eta`] is consistent with it (tested against finite differences). The
//! measured rates are corrected as f = f_meas - b_a, w = w_meas - b_g with the nominal bias
//! estimates, so a bias error enters F with a minus sign.
//!
//! # Notation (Groves)
//!
//! `c_b_n` C_b^n; `f_n` the specific force resolved in the navigation frame; `omega_ie_n`
//! Earth rate; `omega_en_n` transport rate; `omega_in` their sum.
//!
//! # Measurement models ([`measurement`])
//!
//! Non-holonomic constraint and zero-velocity update for ground robots ([`EkfNhc`], navigator
//! `ekf-nhc`), and generic position or position/velocity/attitude fixes with an arbitrary
//! covariance and an attitude-mapping slot ([`PvaMeasurement`]) for the PiDR-EKF. The NHC
//! updates carry their second-order terms ([`second_order`]: the product of the velocity and
//! attitude errors, its mean off the innovation and its covariance added to R).

pub mod attitude;
pub mod autocorrelation;
pub mod blocks;
pub mod consistency;
pub mod current;
pub mod filter;
pub mod hyperparams;
pub mod measurement;
pub mod navigator;
pub mod nhc_fit;
pub mod observability;
pub mod propagation;
pub mod second_order;
pub mod state;
pub mod stops;

pub use attitude::h_eta;
pub use consistency::{
    chi_square_interval, chi_square_quantile, mean_nees_interval, nees, nis, ConsistencySummary,
};
pub use current::{CurrentEkf, CurrentPrior};
pub use filter::{ErrorStateEkf, PositionCheck, UpdateOutcome};
pub use hyperparams::{
    EkfNhcParams, EkfNhcSpec, FilterParams, FilterSpec, ImuFigures, InitialSigma, InitialSpec,
    NhcParams, NhcSpec, NoiseSpec, ZuptParams, ZuptSpec,
};
pub use measurement::{
    BodyVelocity, ForwardSpeed, Measurement, MeasurementModel, NonHolonomic, NonHolonomicAt,
    PositionMeasurement, PvaMeasurement, ZeroVelocity,
};
pub use navigator::{EkfNhc, EkfRunStats, NhcInnovation};
pub use nhc_fit::{fit_nhc_noise, NhcNoiseFit};
pub use state::{ErrorMatrix, ErrorVector, Nominal, ATT, BA, BG, N, POS, VEL};
pub use stops::StopDetector;
