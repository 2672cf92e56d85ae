//! The contact world's settings: [`ContactParams`] (every value measured on a blown-in window,
//! see the crate docs) and the [`Ground`].

use crate::error::ContactError;

/// Friction of every moving body and fixed object (rapier averages the two of a pair).
pub const BODY_FRICTION: f64 = 0.5;
/// Restitution of every moving body and fixed object.
pub const BODY_RESTITUTION: f64 = 0.1;
/// Angular damping of a moving body while it touches something, 1/s: rolling resistance,
/// which rapier lacks.
pub const ROLLING_DAMPING: f64 = 5.0;
/// A body touching something whose centre stays slower than this for [`SETTLE_TIME`] is
/// frozen, m/s. Twice [`REST_SPEED`]: rapier leaves a few small shards lying flat turning on
/// the spot at a few rad/s, their centres wandering at about 1 cm/s.
pub const SETTLE_SPEED: f64 = 0.02;
/// How long a body must stay slow while touching something before it is frozen, s.
pub const SETTLE_TIME: f64 = 0.25;
/// A body is at rest below this speed, m/s (or once rapier has put it to sleep).
pub const REST_SPEED: f64 = 0.01;
/// How far ahead rapier's soft CCD looks for a moving body's contacts, m: a shard falling
/// edge-first at 5 m/s onto the floor dips 6 mm at steps of 1/480 s with it, 12 mm without.
pub const SOFT_CCD: f64 = 0.05;
/// Rapier's length unit, m: its tolerances (allowed penetration, prediction distance, sleep
/// speed) fit shards millimetres thick and centimetres across at 10 cm, not at 1 m.
pub const LENGTH_UNIT: f64 = 0.1;
/// How far ahead contacts are predicted, m: a shard landing at 5 m/s covers 2 cm per step of
/// 1/240 s, and a rocking shard's far corner more, so it meets the floor's contact before it
/// is in the floor. 3 to 6 cm gave the same dips at steps of 1/240 s, but a shard of the
/// `rapier_window` example then crept on the floor at 2.4 cm/s for ever.
pub const PREDICTION: f64 = 0.02;
/// Every collider's contact skin, m: contacts start this far out, which keeps thin prisms from
/// sinking into the ground. Resting shards float this far above it.
pub const CONTACT_SKIN: f64 = 1e-3;
/// A shard whose box (in the pane's plane) is smaller than this collides as that box, m²:
/// rapier 0.36 cannot rest prisms this small on a half-space (they spin up and sink in),
/// while a cuboid rests. Its mass properties stay the exact ones.
pub const SLIVER_AREA: f64 = 1e-4;

/// Rapier's solver substeps per step (its `num_solver_iterations`, 4 by rapier's default): the
/// narrow phase runs once a step, the contact solve and the integration this many times on
/// the step's contacts. Two at steps of 1/320 s is what blast-fracture's scenes use (the
/// crate docs give the dips measured).
pub const SUBSTEPS: usize = 2;

/// What moving bodies collide with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Collisions {
    /// The ground, the fixed objects and each other.
    #[default]
    All,
    /// The ground only: moving bodies pass through the fixed objects and each other.
    GroundOnly,
}

/// How a moving body's inertia tensor reaches rapier.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InertiaConversion {
    /// Rescaled to rapier's working range and back
    /// ([`crate::convert::mass_properties_to_rapier`]): the principal axes are the tensor's at
    /// every scale.
    #[default]
    Rescaled,
    /// As it is ([`crate::convert::mass_properties_to_rapier_direct`]): rapier 0.36 gets the
    /// principal axes of tensors under about 1e-5 kg·m² (shards of a few grams) wrong. What
    /// blast-fracture's bakes use, so that their committed digests stay what they are.
    Direct,
}

/// Settings of a [`crate::ContactWorld`]. Plain data; see [`ContactParams::DEFAULT`], whose
/// values are this crate's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParams {
    /// Friction of every moving body and fixed object, ≥ 0. Default [`BODY_FRICTION`].
    pub friction: f64,
    /// Restitution of every moving body and fixed object, in [0, 1]. Default
    /// [`BODY_RESTITUTION`].
    pub restitution: f64,
    /// Angular damping while a body touches something, 1/s, ≥ 0. Default [`ROLLING_DAMPING`].
    pub rolling_damping: f64,
    /// Freezing speed, m/s, ≥ 0 (0: nothing freezes). Default [`SETTLE_SPEED`].
    pub settle_speed: f64,
    /// How long a body stays slow and touching before it freezes, s, > 0 (infinite: nothing
    /// freezes). Default [`SETTLE_TIME`].
    pub settle_time: f64,
    /// Rest speed, m/s, ≥ 0. Default [`REST_SPEED`].
    pub rest_speed: f64,
    /// Soft-CCD look-ahead of moving bodies, m, ≥ 0. Default [`SOFT_CCD`].
    pub soft_ccd: f64,
    /// Contact skin of every collider, m, ≥ 0. Default [`CONTACT_SKIN`].
    pub contact_skin: f64,
    /// Contact prediction distance, m, ≥ 0. Default [`PREDICTION`].
    pub prediction: f64,
    /// Rapier's length unit, m, > 0. Default [`LENGTH_UNIT`].
    pub length_unit: f64,
    /// Shards with a smaller box collide as their box, m², ≥ 0. Default [`SLIVER_AREA`].
    pub sliver_area: f64,
    /// Solver substeps per step, 1 to 64. Default [`SUBSTEPS`].
    pub substeps: usize,
    /// What moving bodies collide with. Default [`Collisions::All`].
    pub collisions: Collisions,
    /// How inertia tensors reach rapier. Default [`InertiaConversion::Rescaled`].
    pub inertia: InertiaConversion,
}

impl ContactParams {
    /// The crate's constants: what the built-in scenes of blast-fracture use.
    pub const DEFAULT: Self = Self {
        friction: BODY_FRICTION,
        restitution: BODY_RESTITUTION,
        rolling_damping: ROLLING_DAMPING,
        settle_speed: SETTLE_SPEED,
        settle_time: SETTLE_TIME,
        rest_speed: REST_SPEED,
        soft_ccd: SOFT_CCD,
        contact_skin: CONTACT_SKIN,
        prediction: PREDICTION,
        length_unit: LENGTH_UNIT,
        sliver_area: SLIVER_AREA,
        substeps: SUBSTEPS,
        collisions: Collisions::All,
        inertia: InertiaConversion::Rescaled,
    };

    /// Checks every field against the range its doc gives.
    ///
    /// # Errors
    /// [`ContactError::InvalidParameter`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), ContactError> {
        let non_negative = |name, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(ContactError::InvalidParameter {
                    name,
                    value,
                    expected: "finite and >= 0",
                })
            }
        };
        non_negative("friction", self.friction)?;
        if !(0.0..=1.0).contains(&self.restitution) {
            return Err(ContactError::InvalidParameter {
                name: "restitution",
                value: self.restitution,
                expected: "in [0, 1]",
            });
        }
        non_negative("rolling_damping", self.rolling_damping)?;
        non_negative("settle_speed", self.settle_speed)?;
        // Infinite is allowed: nothing freezes.
        if self.settle_time.is_nan() || self.settle_time <= 0.0 {
            return Err(ContactError::InvalidParameter {
                name: "settle_time",
                value: self.settle_time,
                expected: "> 0",
            });
        }
        non_negative("rest_speed", self.rest_speed)?;
        non_negative("soft_ccd", self.soft_ccd)?;
        non_negative("contact_skin", self.contact_skin)?;
        non_negative("prediction", self.prediction)?;
        if !(self.length_unit.is_finite() && self.length_unit > 0.0) {
            return Err(ContactError::InvalidParameter {
                name: "length_unit",
                value: self.length_unit,
                expected: "finite and > 0",
            });
        }
        non_negative("sliver_area", self.sliver_area)?;
        if !(1..=64).contains(&self.substeps) {
            return Err(ContactError::InvalidParameter {
                name: "substeps",
                value: self.substeps as f64,
                expected: "an integer in [1, 64]",
            });
        }
        Ok(())
    }
}

impl Default for ContactParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The ground: the plane y = `height`, solid below (a rapier half-space, so nothing tunnels
/// through it). Plain data; see [`Ground::DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    /// Height of the plane, m. Default 0.
    pub height: f64,
    /// Coulomb friction coefficient, ≥ 0. Default 0.6.
    pub friction: f64,
    /// Restitution, in [0, 1]. Default 0.1.
    pub restitution: f64,
}

impl Ground {
    /// Level ground at y = 0, friction 0.6, restitution 0.1.
    pub const DEFAULT: Self = Self {
        height: 0.0,
        friction: 0.6,
        restitution: 0.1,
    };

    /// The default ground at `height` m.
    pub const fn at(height: f64) -> Self {
        Self {
            height,
            ..Self::DEFAULT
        }
    }

    /// Checks every field against the range its doc gives.
    ///
    /// # Errors
    /// [`ContactError::InvalidParameter`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), ContactError> {
        let invalid = |name, value, expected| ContactError::InvalidParameter {
            name,
            value,
            expected,
        };
        if !self.height.is_finite() {
            return Err(invalid("ground.height", self.height, "finite"));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(invalid("ground.friction", self.friction, "finite and >= 0"));
        }
        if !(0.0..=1.0).contains(&self.restitution) {
            return Err(invalid("ground.restitution", self.restitution, "in [0, 1]"));
        }
        Ok(())
    }
}

impl Default for Ground {
    fn default() -> Self {
        Self::DEFAULT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert!(ContactParams::DEFAULT.validate().is_ok());
        assert!(Ground::DEFAULT.validate().is_ok());
        let p = ContactParams {
            restitution: 1.5,
            ..ContactParams::DEFAULT
        };
        let e = p.validate().unwrap_err().to_string();
        assert_eq!(e, "invalid restitution: 1.5 (expected in [0, 1])");
        let p = ContactParams {
            length_unit: 0.0,
            ..ContactParams::DEFAULT
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("length_unit")
        );
        let g = Ground {
            friction: f64::NAN,
            ..Ground::DEFAULT
        };
        assert!(
            g.validate()
                .unwrap_err()
                .to_string()
                .contains("ground.friction")
        );
        let p = ContactParams {
            settle_time: f64::INFINITY,
            ..ContactParams::DEFAULT
        };
        assert!(p.validate().is_ok());
    }
}
