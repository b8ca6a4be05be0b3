//! The paper's experiments (Secs. II and IV): the three set-ups simulated as the camera films
//! them ([`setups`]), the analysis of rotation-angle series ([`analysis`]), angle files in and
//! analysis files out ([`angle_files`]), and the report of `rollchain experiment` ([`report`]).

pub mod analysis;
pub mod angle_files;
pub mod report;
pub mod setups;
