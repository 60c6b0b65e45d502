//! Frames in the types: vectors that know their frame and rotations that only chain when frames do.
//!
//! - [`Nav`]: the navigation frame n, East–North–Up.
//! - [`Body`]: the body frame b, x right, y forward, z up (normal to the base, the spin axis).
//!
//! A [`Rotation<From, To>`] is the direction-cosine matrix `C_from^to` with `v_to = C · v_from`.

use crate::angle::Turn;
use core::marker::PhantomData;
use core::ops::{Add, Mul, Sub};

/// The navigation frame n: x East, y North, z Up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Nav;
/// The body frame b: x right, y forward, z up (the platform's rotation axis).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Body;

/// A vector resolved in frame `F`.
#[derive(Debug, PartialEq)]
pub struct Vector<F> {
    /// First component (East in [`Nav`], right in [`Body`]).
    pub x: f64,
    /// Second component (North in [`Nav`], forward in [`Body`]).
    pub y: f64,
    /// Third component (Up in both frames).
    pub z: f64,
    frame: PhantomData<F>,
}

impl<F> Clone for Vector<F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F> Copy for Vector<F> {}

impl<F> Vector<F> {
    /// A vector from its components in frame `F`.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self {
            x,
            y,
            z,
            frame: PhantomData,
        }
    }

    /// The scalar product.
    pub fn dot(self, other: Self) -> f64 {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// The Euclidean norm.
    pub fn norm(self) -> f64 {
        libm::sqrt(self.dot(self))
    }
}

impl Vector<Nav> {
    /// A navigation-frame vector from its East, North and Up components.
    pub const fn enu(east: f64, north: f64, up: f64) -> Self {
        Self::new(east, north, up)
    }
}

impl Vector<Body> {
    /// A body-frame vector from its right, forward and up components.
    pub const fn rfu(right: f64, forward: f64, up: f64) -> Self {
        Self::new(right, forward, up)
    }
}

impl<F> Add for Vector<F> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<F> Sub for Vector<F> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<F> Mul<f64> for Vector<F> {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self::new(self.x * k, self.y * k, self.z * k)
    }
}

/// The rotation taking vectors resolved in `From` to vectors resolved in `To`:
/// the direction-cosine matrix `C_From^To`, `v_To = C · v_From`.
#[derive(Debug, PartialEq)]
pub struct Rotation<From, To> {
    /// Row-major matrix elements `m[row][column]`.
    pub m: [[f64; 3]; 3],
    frames: PhantomData<(From, To)>,
}

impl<From, To> Clone for Rotation<From, To> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<From, To> Copy for Rotation<From, To> {}

impl<From, To> Rotation<From, To> {
    /// A rotation from its matrix (rows of `C_From^To`). The caller guarantees orthonormality.
    pub const fn from_matrix(m: [[f64; 3]; 3]) -> Self {
        Self {
            m,
            frames: PhantomData,
        }
    }

    /// `v_To = C · v_From`.
    pub fn apply(&self, v: Vector<From>) -> Vector<To> {
        let m = &self.m;
        Vector::new(
            m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
        )
    }

    /// The inverse rotation `C_To^From = (C_From^To)ᵀ`.
    pub fn inverse(&self) -> Rotation<To, From> {
        let m = &self.m;
        Rotation::from_matrix([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }

    /// `C_From^Next = C_To^Next · C_From^To`: first `self`, then `next`.
    pub fn then<Next>(&self, next: &Rotation<To, Next>) -> Rotation<From, Next> {
        let (a, b) = (&next.m, &self.m);
        let mut m = [[0.0; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
            }
        }
        Rotation::from_matrix(m)
    }
}

/// Passive elementary rotation about x: `R_x(a) = [[1,0,0],[0,c,s],[0,−s,c]]`.
pub fn rot_x<From, To>(a: f64) -> Rotation<From, To> {
    rot_x_by(Turn::of(a))
}

/// [`rot_x`] of an angle given by its sine and cosine.
pub fn rot_x_by<From, To>(a: Turn) -> Rotation<From, To> {
    let (s, c) = (a.sin, a.cos);
    Rotation::from_matrix([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
}

/// Passive elementary rotation about y: `R_y(a) = [[c,0,−s],[0,1,0],[s,0,c]]`.
pub fn rot_y<From, To>(a: f64) -> Rotation<From, To> {
    rot_y_by(Turn::of(a))
}

/// [`rot_y`] of an angle given by its sine and cosine.
pub fn rot_y_by<From, To>(a: Turn) -> Rotation<From, To> {
    let (s, c) = (a.sin, a.cos);
    Rotation::from_matrix([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
}

/// Passive elementary rotation about z: `R_z(a) = [[c,s,0],[−s,c,0],[0,0,1]]`.
pub fn rot_z<From, To>(a: f64) -> Rotation<From, To> {
    rot_z_by(Turn::of(a))
}

/// [`rot_z`] of an angle given by its sine and cosine.
pub fn rot_z_by<From, To>(a: Turn) -> Rotation<From, To> {
    let (s, c) = (a.sin, a.cos);
    Rotation::from_matrix([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
}
