//! Experiments of the paper's kind (Secs. II and IV): a set-up ([`setup`], read from a file by
//! [`setup_file`]; the paper's three ship as files) simulated as the camera films it
//! ([`setups`]), with the confinement's push of [`push`]; the analysis of rotation-angle series
//! ([`analysis`]), angle files in and analysis files out ([`angle_files`]), the statistics a
//! fit matches ([`statistics`]), the quasi-static chain of its replicas ([`quasi_static`]), the
//! fit of the push to a record ([`fit`]), and the report of `rollchain experiment` ([`report`]).

pub mod analysis;
pub mod angle_files;
pub mod fit;
pub mod push;
pub mod quasi_static;
pub mod report;
pub mod setup;
pub mod setup_file;
pub mod setups;
pub mod statistics;
