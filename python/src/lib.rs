//! Python bindings of rollchain (issue 28, groundwork): `Chain`, a chain of run-time length
//! (up to the harness's capacity) in f64, stepped from Rust without a Python-level loop.
//! Reduced units: forces in m g, time in v_p / g, angular velocity in v_p / R.

use numpy::{PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rollchain::{Control, Friction};
use rollchain_host::run::{build, Drive, DynChain, Scene, StepperChoice};
use std::sync::Mutex;

create_exception!(
    rollchain,
    StepError,
    PyRuntimeError,
    "An inadmissible step: the chain is left as it was before it."
);

/// A chain of `cylinders` rigid cylinders between two walls on a plane moving at `v_p`.
#[pyclass(module = "rollchain")]
struct Chain {
    /// Locked while stepping, which runs without the GIL.
    chain: Mutex<Box<dyn DynChain>>,
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

#[pymethods]
impl Chain {
    /// `Chain(cylinders, mu, mu_plane, mu_wall=0.0, control="total", compression=1.4,
    /// dt=0.01, stepper="implicit")`: a constant compression (m g) on the total (`N_0 + N_L`)
    /// or the left force, time step `dt` (v_p / g), from rest.
    #[new]
    #[pyo3(signature = (cylinders, mu, mu_plane, mu_wall=0.0, control="total", compression=1.4, dt=0.01, stepper="implicit"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        cylinders: usize,
        mu: f64,
        mu_plane: f64,
        mu_wall: f64,
        control: &str,
        compression: f64,
        dt: f64,
        stepper: &str,
    ) -> PyResult<Self> {
        let mut scene = Scene::new(
            cylinders,
            Friction { mu, mu_plane },
            Drive::Constant { mean: compression },
            dt,
            0,
        );
        scene.mu_wall = mu_wall;
        scene.control = match control {
            "total" => Control::Total,
            "left" => Control::Left,
            c => {
                return Err(value_error(format!(
                    "control = {c:?}: \"total\" or \"left\""
                )))
            }
        };
        scene.stepper = match stepper {
            "implicit" => StepperChoice::Implicit,
            "sign" => StepperChoice::Sign,
            s => {
                return Err(value_error(format!(
                    "stepper = {s:?}: \"implicit\" or \"sign\""
                )))
            }
        };
        Ok(Chain {
            chain: Mutex::new(build(&scene).map_err(value_error)?),
        })
    }

    /// `run(steps, every=1)`: `steps` steps, sampled at the start and every `every` steps;
    /// a dict of NumPy arrays `t` (n,), `omega` and `theta` (n, L).
    #[pyo3(signature = (steps, every=1))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        steps: u64,
        every: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        if every == 0 {
            return Err(value_error("every = 0: at least 1"));
        }
        let chain = &self.chain;
        let (t, omega, theta, failed) = py.allow_threads(|| {
            let mut c = chain.lock().unwrap_or_else(|e| e.into_inner());
            let (mut t, mut omega, mut theta) = (Vec::new(), Vec::new(), Vec::new());
            let mut sample = |c: &dyn DynChain| {
                t.push(c.time());
                omega.push(c.omega().to_vec());
                theta.push(c.theta());
            };
            sample(c.as_ref());
            let mut failed = None;
            for k in 1..=steps {
                if let Err(e) = c.step(None) {
                    failed = Some(e.to_string());
                    break;
                }
                if k % every == 0 || k == steps {
                    sample(c.as_ref());
                }
            }
            (t, omega, theta, failed)
        });
        if let Some(e) = failed {
            return Err(StepError::new_err(e));
        }
        let d = PyDict::new(py);
        d.set_item("t", PyArray1::from_vec(py, t))?;
        d.set_item(
            "omega",
            PyArray2::from_vec2(py, &omega).map_err(value_error)?,
        )?;
        d.set_item(
            "theta",
            PyArray2::from_vec2(py, &theta).map_err(value_error)?,
        )?;
        Ok(d)
    }

    /// `omega'_1..omega'_L`.
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let c = self.chain.lock().unwrap_or_else(|e| e.into_inner());
        PyArray1::from_slice(py, c.omega())
    }

    /// `t'`.
    #[getter]
    fn time(&self) -> f64 {
        self.chain.lock().unwrap_or_else(|e| e.into_inner()).time()
    }
}

#[pymodule]
fn _rollchain(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Chain>()?;
    m.add("StepError", m.py().get_type::<StepError>())?;
    Ok(())
}
