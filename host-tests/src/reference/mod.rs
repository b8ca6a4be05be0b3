//! The references every result is checked against: the analytic oracle of Sec. III B
//! ([`oracle`], with [`predictions`] as JSON), and the exact event-driven solution of the
//! generalised Coulomb law ([`event_driven`], on the dense solve of [`dense_solve`]).

pub mod dense_solve;
pub mod event_driven;
pub mod oracle;
pub mod predictions;
