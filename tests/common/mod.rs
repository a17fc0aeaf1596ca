//! Helpers shared by the integration tests of the facade crate.

pub mod corpus;
