//! Conversion between the kernel's reduced units and SI.
//!
//! Reduced units (Sec. III A): forces in `m g`, time `t' = t g / v_p`, angular velocity
//! `omega' = omega R / v_p`; hence angles `theta' = theta R g / v_p^2`.

use crate::error::ParamError;
use crate::float::Float;
use crate::params::positive;

/// Physical scales of an experiment: radius `R` (m), mass `m` (kg), gravity `g` (m/s^2),
/// plane speed `v_p` (m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SiScales<F> {
    radius: F,
    mass: F,
    gravity: F,
    plane_speed: F,
}

impl SiScales<f64> {
    /// The paper's experiment (Sec. II): Plexiglas cylinders `R = 12.5 mm`, `m = 56.1 g`,
    /// `g = 9.81 m/s^2`, plane speed `v_p = 75 um/s`. Rolling (`omega' = 1`) is then
    /// `v_p / R = 6e-3 rad/s = 0.34 deg/s`, the paper's `omega_p`.
    pub const EXPERIMENT: Self = Self {
        radius: 12.5e-3,
        mass: 56.1e-3,
        gravity: 9.81,
        plane_speed: 75e-6,
    };
}

/// The rig's four scales, by name ([`SiScales::new`] checks them: all finite and positive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rig<F> {
    /// Cylinder radius `R` (m).
    pub radius: F,
    /// Cylinder mass `m` (kg).
    pub mass: F,
    /// Gravity `g` (m/s^2).
    pub gravity: F,
    /// Plane speed `v_p` (m/s).
    pub plane_speed: F,
}

impl<F: Float> SiScales<F> {
    /// The scales of the rig `r`, or the one it refuses.
    pub fn new(r: Rig<F>) -> Result<Self, ParamError> {
        let Rig {
            radius,
            mass,
            gravity,
            plane_speed,
        } = r;
        Ok(Self {
            radius: positive("radius", radius)?,
            mass: positive("mass", mass)?,
            gravity: positive("gravity", gravity)?,
            plane_speed: positive("plane_speed", plane_speed)?,
        })
    }
    /// Radius `R` (m).
    pub fn radius(&self) -> F {
        self.radius
    }
    /// Mass `m` (kg).
    pub fn mass(&self) -> F {
        self.mass
    }
    /// Gravity `g` (m/s^2).
    pub fn gravity(&self) -> F {
        self.gravity
    }
    /// Plane speed `v_p` (m/s).
    pub fn plane_speed(&self) -> F {
        self.plane_speed
    }
    /// Seconds from reduced time: `t = t' v_p / g`.
    pub fn seconds(&self, t_reduced: F) -> F {
        t_reduced * self.plane_speed / self.gravity
    }
    /// Reduced time from seconds: `t' = t g / v_p`.
    pub fn reduced_time(&self, seconds: F) -> F {
        seconds * self.gravity / self.plane_speed
    }
    /// rad/s from reduced angular velocity: `omega = omega' v_p / R`.
    pub fn rad_per_second(&self, omega_reduced: F) -> F {
        omega_reduced * self.plane_speed / self.radius
    }
    /// Radians from a reduced angle: `theta = theta' v_p^2 / (g R)`.
    pub fn radians(&self, theta_reduced: F) -> F {
        theta_reduced * self.plane_speed * self.plane_speed / (self.gravity * self.radius)
    }
    /// Newtons from a force in units of m g.
    pub fn newtons(&self, force_reduced: F) -> F {
        force_reduced * self.mass * self.gravity
    }
}
