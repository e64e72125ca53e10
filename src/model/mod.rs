//! The physical model: sub-systems and their assembly (no files, no CLI).
pub mod contact;
pub mod foundation;
pub mod irregularity;
pub mod linear;
pub mod rail;
pub mod system;
pub mod wagon;
