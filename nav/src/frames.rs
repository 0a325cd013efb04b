//! Frame-tagged vectors and rotations.
//!
//! A [`Vec3<F>`] is a physical 3-vector resolved in frame `F`; a [`Rotation<A, B>`] maps vectors
//! resolved in `A` to vectors resolved in `B` (it is the DCM C_A^B). Both are thin wrappers over
//! nalgebra's `Vector3<f64>` and `UnitQuaternion<f64>`; all algebra is nalgebra's.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::fmt;
use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A reference frame marker.
pub trait Frame: Copy + Clone + fmt::Debug + Default + PartialEq + Send + Sync + 'static {
    /// Short name used in debug output.
    const NAME: &'static str;
}

/// Body frame: x forward, y right, z down, at the vehicle reference point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Body;
/// IMU case frame: the sensor's own axes (mounted on the body with a rotation and lever arm).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Imu;
/// Local-level navigation frame: north, east, down.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Nav;
/// Earth-centred Earth-fixed frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ecef;

impl Frame for Body {
    const NAME: &'static str = "body";
}
impl Frame for Imu {
    const NAME: &'static str = "imu";
}
impl Frame for Nav {
    const NAME: &'static str = "nav";
}
impl Frame for Ecef {
    const NAME: &'static str = "ecef";
}

/// A 3-vector resolved in frame `F`.
#[derive(Clone, Copy, PartialEq)]
pub struct Vec3<F: Frame> {
    v: Vector3<f64>,
    frame: PhantomData<F>,
}

impl<F: Frame> fmt::Debug for Vec3<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Vec3<{}>[{}, {}, {}]",
            F::NAME,
            self.v.x,
            self.v.y,
            self.v.z
        )
    }
}

impl<F: Frame> Default for Vec3<F> {
    fn default() -> Self {
        Self::zeros()
    }
}

impl<F: Frame> Vec3<F> {
    /// A vector from its three components in frame `F`.
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Self::from_vector(Vector3::new(x, y, z))
    }
    /// Tags a raw nalgebra vector with frame `F`.
    pub fn from_vector(v: Vector3<f64>) -> Self {
        Self {
            v,
            frame: PhantomData,
        }
    }
    /// The zero vector.
    pub fn zeros() -> Self {
        Self::from_vector(Vector3::zeros())
    }
    /// The raw components (the frame tag is dropped).
    pub fn vector(&self) -> Vector3<f64> {
        self.v
    }
    /// First component.
    pub fn x(&self) -> f64 {
        self.v.x
    }
    /// Second component.
    pub fn y(&self) -> f64 {
        self.v.y
    }
    /// Third component.
    pub fn z(&self) -> f64 {
        self.v.z
    }
    /// Euclidean norm.
    pub fn norm(&self) -> f64 {
        self.v.norm()
    }
    /// Dot product with a vector in the same frame.
    pub fn dot(&self, other: &Self) -> f64 {
        self.v.dot(&other.v)
    }
    /// Cross product with a vector in the same frame.
    pub fn cross(&self, other: &Self) -> Self {
        Self::from_vector(self.v.cross(&other.v))
    }
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.v.iter().all(|c| c.is_finite())
    }
    /// Components as an array.
    pub fn to_array(&self) -> [f64; 3] {
        [self.v.x, self.v.y, self.v.z]
    }
}

impl<F: Frame> Add for Vec3<F> {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        Self::from_vector(self.v + rhs.v)
    }
}
impl<F: Frame> AddAssign for Vec3<F> {
    fn add_assign(&mut self, rhs: Self) {
        self.v += rhs.v;
    }
}
impl<F: Frame> Sub for Vec3<F> {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        Self::from_vector(self.v - rhs.v)
    }
}
impl<F: Frame> SubAssign for Vec3<F> {
    fn sub_assign(&mut self, rhs: Self) {
        self.v -= rhs.v;
    }
}
impl<F: Frame> Neg for Vec3<F> {
    type Output = Self;
    fn neg(self) -> Self {
        Self::from_vector(-self.v)
    }
}
impl<F: Frame> Mul<f64> for Vec3<F> {
    type Output = Self;
    fn mul(self, rhs: f64) -> Self {
        Self::from_vector(self.v * rhs)
    }
}
impl<F: Frame> Mul<Vec3<F>> for f64 {
    type Output = Vec3<F>;
    fn mul(self, rhs: Vec3<F>) -> Vec3<F> {
        Vec3::from_vector(rhs.v * self)
    }
}

/// A rotation that maps vectors resolved in `From` to vectors resolved in `To` (the DCM
/// C_From^To), stored as a unit quaternion.
#[derive(Clone, Copy, PartialEq)]
pub struct Rotation<From: Frame, To: Frame> {
    q: UnitQuaternion<f64>,
    frames: PhantomData<(From, To)>,
}

impl<A: Frame, B: Frame> fmt::Debug for Rotation<A, B> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Rotation<{} -> {}>{:?}",
            A::NAME,
            B::NAME,
            self.q.coords.as_slice()
        )
    }
}

impl<A: Frame, B: Frame> Rotation<A, B> {
    /// The identity rotation (frames aligned).
    pub fn identity() -> Self {
        Self::from_quaternion(UnitQuaternion::identity())
    }
    /// Tags a unit quaternion (active rotation taking `A`-resolved components to `B`).
    pub fn from_quaternion(q: UnitQuaternion<f64>) -> Self {
        Self {
            q,
            frames: PhantomData,
        }
    }
    /// From a direction cosine matrix C_A^B; the matrix is re-orthonormalised.
    pub fn from_matrix(m: &Matrix3<f64>) -> Self {
        let rot = nalgebra::Rotation3::from_matrix(m);
        Self::from_quaternion(UnitQuaternion::from_rotation_matrix(&rot))
    }
    /// The rotation by the rotation vector `phi` (exponential map), applied as C_A^B.
    pub fn from_rotation_vector(phi: Vector3<f64>) -> Self {
        Self::from_quaternion(crate::so3::exp_quaternion(&phi))
    }
    /// The underlying quaternion.
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        self.q
    }
    /// The direction cosine matrix C_A^B.
    pub fn matrix(&self) -> Matrix3<f64> {
        self.q.to_rotation_matrix().into_inner()
    }
    /// The rotation vector (logarithm map).
    pub fn rotation_vector(&self) -> Vector3<f64> {
        self.q.scaled_axis()
    }
    /// The inverse rotation C_B^A.
    pub fn inverse(&self) -> Rotation<B, A> {
        Rotation::from_quaternion(self.q.inverse())
    }
    /// Angle of the rotation taking `self` to `other` \[rad\].
    pub fn angle_to(&self, other: &Self) -> f64 {
        self.q.angle_to(&other.q)
    }
    /// Applies a right-multiplied incremental rotation: C_A^B * exp([phi x]) with `phi`
    /// resolved in `A` (used for body-frame attitude increments).
    pub fn rotated_in_source(&self, phi: Vector3<f64>) -> Self {
        Self::from_quaternion(self.q * crate::so3::exp_quaternion(&phi))
    }
    /// Applies a left-multiplied incremental rotation: exp(-[zeta x]) * C_A^B with `zeta`
    /// resolved in `B` (the target frame rotating by `zeta` relative to inertial space).
    pub fn rotated_target(&self, zeta: Vector3<f64>) -> Self {
        Self::from_quaternion(crate::so3::exp_quaternion(&-zeta) * self.q)
    }
    /// Renormalises the quaternion to first order, q (3 - |q|^2) / 2 (nalgebra's
    /// `renormalize_fast`): exact to round-off when |q| is 1 to round-off, as after a product
    /// of unit quaternions; no square root or division, for the strapdown steps.
    #[inline]
    pub fn renormalized_fast(&self) -> Self {
        let mut q = self.q;
        q.renormalize_fast();
        Self::from_quaternion(q)
    }
    /// Renormalises the quaternion (guards round-off over long runs).
    pub fn renormalized(&self) -> Self {
        Self::from_quaternion(UnitQuaternion::new_normalize(self.q.into_inner()))
    }
}

impl<A: Frame, B: Frame> Mul<Vec3<A>> for Rotation<A, B> {
    type Output = Vec3<B>;
    fn mul(self, rhs: Vec3<A>) -> Vec3<B> {
        Vec3::from_vector(self.q * rhs.v)
    }
}

impl<A: Frame, B: Frame, C: Frame> Mul<Rotation<A, B>> for Rotation<B, C> {
    type Output = Rotation<A, C>;
    fn mul(self, rhs: Rotation<A, B>) -> Rotation<A, C> {
        Rotation::from_quaternion(self.q * rhs.q)
    }
}

/// Skew-symmetric matrix [v x] such that [v x] w = v x w.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    v.cross_matrix()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn rotation_round_trip_is_identity(x in -3.0..3.0f64, y in -3.0..3.0f64, z in -3.0..3.0f64,
                                           a in -10.0..10.0f64, b in -10.0..10.0f64, c in -10.0..10.0f64) {
            let r: Rotation<Body, Nav> = Rotation::from_rotation_vector(Vector3::new(x, y, z));
            let v = Vec3::<Body>::new(a, b, c);
            let back = r.inverse() * (r * v);
            prop_assert!((back - v).norm() < 1e-12 * (1.0 + v.norm()));
            let m = r.matrix();
            prop_assert!((m * m.transpose() - Matrix3::identity()).norm() < 1e-12);
            prop_assert!((m.determinant() - 1.0).abs() < 1e-12);
        }

        #[test]
        fn matrix_and_quaternion_agree(x in -3.0..3.0f64, y in -3.0..3.0f64, z in -3.0..3.0f64) {
            let r: Rotation<Body, Nav> = Rotation::from_rotation_vector(Vector3::new(x, y, z));
            let v = Vec3::<Body>::new(0.3, -1.2, 2.0);
            let via_m = r.matrix() * v.vector();
            prop_assert!((via_m - (r * v).vector()).norm() < 1e-12);
            let r2 = Rotation::<Body, Nav>::from_matrix(&r.matrix());
            prop_assert!(r.angle_to(&r2) < 1e-9);
        }
    }

    #[test]
    fn composition_chains_frames() {
        let c_i_b: Rotation<Imu, Body> =
            Rotation::from_rotation_vector(Vector3::new(0.0, 0.0, 0.5));
        let c_b_n: Rotation<Body, Nav> =
            Rotation::from_rotation_vector(Vector3::new(0.0, 0.0, 0.25));
        let c_i_n: Rotation<Imu, Nav> = c_b_n * c_i_b;
        let expected: Rotation<Imu, Nav> =
            Rotation::from_rotation_vector(Vector3::new(0.0, 0.0, 0.75));
        assert!(c_i_n.angle_to(&expected) < 1e-12);
    }

    #[test]
    fn increments_rotate_the_right_side() {
        let c: Rotation<Body, Nav> = Rotation::identity();
        let yawed = c.rotated_in_source(Vector3::new(0.0, 0.0, 0.1));
        // body yawed right by 0.1 rad: body x now points slightly east
        let x_n = yawed * Vec3::<Body>::new(1.0, 0.0, 0.0);
        assert!((x_n.y() - 0.1f64.sin()).abs() < 1e-12);
        // nav frame rotating by +0.1 about down makes the same body look rotated by -0.1
        let nav_rot = c.rotated_target(Vector3::new(0.0, 0.0, 0.1));
        let x_n2 = nav_rot * Vec3::<Body>::new(1.0, 0.0, 0.0);
        assert!((x_n2.y() + 0.1f64.sin()).abs() < 1e-12);
    }
}
