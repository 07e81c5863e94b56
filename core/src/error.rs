//! Error types. One small enum per fallible operation; all are `Copy`, print one
//! line that names the cause, and implement `core::error::Error`.

use core::fmt;

/// A parameter outside its allowed range, or a box too small for the kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamError {
    /// `field` has `value`, outside `allowed`.
    OutOfRange {
        /// Name of the parameter, as in scene files (`eta`, `dt`, `box.x`, ...).
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words (`"> 0 and finite"`).
        allowed: &'static str,
    },
    /// `field` names an option this build cannot honour.
    Unsupported {
        /// Name of the parameter (`normals`, ...).
        field: &'static str,
        /// The rejected option, by its scene-file name.
        value: &'static str,
        /// What this build allows instead, in words.
        allowed: &'static str,
    },
    /// Fewer than 3 cells of the kernel support fit along `axis`.
    BoxTooSmall {
        /// 0, 1, 2 for x, y, z.
        axis: u8,
        /// Box length along the axis.
        length: f64,
        /// Kernel support radius.
        support: f64,
    },
}

impl ParamError {
    pub(crate) fn range(field: &'static str, value: crate::Real, allowed: &'static str) -> Self {
        ParamError::OutOfRange {
            field,
            value: value as f64,
            allowed,
        }
    }
}

const AXES: [&str; 3] = ["x", "y", "z"];

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ParamError::OutOfRange {
                field,
                value,
                allowed,
            } => {
                write!(f, "{field} = {value} is out of range: allowed {allowed}")
            }
            ParamError::Unsupported {
                field,
                value,
                allowed,
            } => write!(
                f,
                "{field} = \"{value}\" is not supported by this build: allowed {allowed}"
            ),
            ParamError::BoxTooSmall {
                axis,
                length,
                support,
            } => write!(
                f,
                "box.{} = {length} holds fewer than 3 cells of the kernel support {support}: \
                 allowed box.{} >= {}",
                AXES[axis as usize % 3],
                AXES[axis as usize % 3],
                3.0 * support
            ),
        }
    }
}

impl core::error::Error for ParamError {}

/// Storage is full: the rejected item is handed back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapacityError<T> {
    /// The item that did not fit.
    pub item: T,
    /// The capacity that was reached.
    pub capacity: usize,
}

impl<T> fmt::Display for CapacityError<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "capacity of {} reached", self.capacity)
    }
}

impl<T: fmt::Debug> core::error::Error for CapacityError<T> {}

/// Building a simulation from parameters, storage and particles failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BuildError {
    /// A parameter is invalid.
    Param(ParamError),
    /// A storage slice is shorter (or longer) than required.
    Storage {
        /// Which slice.
        field: &'static str,
        /// Its length.
        len: usize,
        /// The length required.
        needed: usize,
    },
    /// Two particles share an id.
    DuplicateId(u32),
    /// A particle's kind is not below the number of kinds.
    UnknownKind {
        /// Particle id.
        id: u32,
        /// Its kind.
        kind: u8,
    },
    /// A particle has a non-finite position or velocity.
    NonFinite {
        /// Particle id.
        id: u32,
    },
    /// A bond names a particle id that was never added, or bonds a particle to itself.
    BadBond {
        /// Index of the bond in insertion order.
        bond: usize,
        /// The offending id.
        id: u32,
    },
    /// A chain's beads are not consecutive ids that are all present.
    BadChain {
        /// Index of the chain.
        chain: usize,
    },
    /// A bond starts at or beyond the FENE maximum extension.
    BondTooLong {
        /// Bond index.
        bond: usize,
        /// Its length.
        length: f64,
        /// FENE `R0`.
        r0: f64,
    },
    /// A particle or bond breaks the walls' rules ([`crate::Walls`]).
    Wall {
        /// Particle id.
        id: u32,
        /// The rule broken, and what is allowed.
        rule: &'static str,
    },
    /// The initial force evaluation failed.
    Step(StepError),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            BuildError::Param(e) => e.fmt(f),
            BuildError::Storage { field, len, needed } => {
                write!(f, "storage `{field}` has length {len}, {needed} needed")
            }
            BuildError::DuplicateId(id) => write!(f, "particle id {id} is used twice"),
            BuildError::UnknownKind { id, kind } => {
                write!(f, "particle {id} has kind {kind}, which has no mass")
            }
            BuildError::NonFinite { id } => {
                write!(f, "particle {id} has a non-finite position or velocity")
            }
            BuildError::BadBond { bond, id } => {
                write!(
                    f,
                    "bond {bond} names particle {id}, which does not exist or is its other end"
                )
            }
            BuildError::BadChain { chain } => {
                write!(f, "chain {chain} is not a run of consecutive existing ids")
            }
            BuildError::BondTooLong { bond, length, r0 } => write!(
                f,
                "bond {bond} starts at length {length}, at or beyond R0 = {r0}: allowed length < R0"
            ),
            BuildError::Wall { id, rule } => write!(f, "particle {id}: {rule}"),
            BuildError::Step(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for BuildError {}

impl From<ParamError> for BuildError {
    fn from(e: ParamError) -> Self {
        BuildError::Param(e)
    }
}

impl From<StepError> for BuildError {
    fn from(e: StepError) -> Self {
        BuildError::Step(e)
    }
}

/// Which quantity went non-finite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Position.
    Position,
    /// Velocity.
    Velocity,
    /// Total force.
    Force,
    /// Number density or pressure.
    Density,
}

impl Quantity {
    /// Lower-case name.
    pub const fn name(self) -> &'static str {
        match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Force => "force",
            Quantity::Density => "density",
        }
    }
}

/// A time step failed. The simulation keeps the last good state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    /// A quantity of a particle is NaN or infinite.
    NonFinite {
        /// The step being computed.
        step: u64,
        /// Particle id.
        particle: u32,
        /// What went non-finite.
        quantity: Quantity,
    },
    /// A number density is not positive.
    DensityNotPositive {
        /// The step being computed.
        step: u64,
        /// Particle id.
        particle: u32,
        /// The density.
        value: f64,
    },
    /// A FENE bond reached `R0`.
    BondBroken {
        /// The step being computed.
        step: u64,
        /// Bond index.
        bond: usize,
        /// Its length.
        length: f64,
        /// FENE `R0`.
        r0: f64,
    },
    /// A particle moves faster than the limit (a multiple of the sound speed).
    TooFast {
        /// The step being computed.
        step: u64,
        /// Particle id.
        particle: u32,
        /// Its speed.
        speed: f64,
        /// The limit.
        limit: f64,
    },
}

impl StepError {
    /// The step at which the failure happened.
    pub fn step(&self) -> u64 {
        match *self {
            StepError::NonFinite { step, .. }
            | StepError::DensityNotPositive { step, .. }
            | StepError::BondBroken { step, .. }
            | StepError::TooFast { step, .. } => step,
        }
    }
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            StepError::NonFinite {
                step,
                particle,
                quantity,
            } => {
                write!(
                    f,
                    "step {step}: {} of particle {particle} is not finite",
                    quantity.name()
                )
            }
            StepError::DensityNotPositive {
                step,
                particle,
                value,
            } => {
                write!(
                    f,
                    "step {step}: density of particle {particle} is {value}, not positive"
                )
            }
            StepError::BondBroken {
                step,
                bond,
                length,
                r0,
            } => {
                write!(
                    f,
                    "step {step}: bond {bond} reached length {length} >= R0 = {r0}"
                )
            }
            StepError::TooFast {
                step,
                particle,
                speed,
                limit,
            } => write!(
                f,
                "step {step}: particle {particle} moves at {speed}, above the limit {limit} \
                 (10 sound speeds)"
            ),
        }
    }
}

impl core::error::Error for StepError {}
