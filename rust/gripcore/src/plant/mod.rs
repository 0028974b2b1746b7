//! The plant block of Fig. 2: the gripper's six axes, each a mass ([`mass`]) driven by its
//! torque against LuGre friction ([`friction`]) and, past its contact point, the object's
//! stiffness ([`contact`]); [`gripper`] joins them into the six-axis right-hand side.

pub mod contact;
pub mod friction;
pub mod gripper;
pub mod mass;

pub use contact::Contact;
pub use friction::{Friction, FrictionModel, FrictionSign, LugreAxis};
pub use gripper::{Gripper, PlantEval, PlantState};
pub use mass::MassFormula;
