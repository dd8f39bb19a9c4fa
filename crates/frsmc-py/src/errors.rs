//! The one place where core errors become Python exceptions: the classes of `frsmc.errors`,
//! so that users catch `frsmc.ConfigError` (a `ValueError`) and `frsmc.DivergenceError`.

use frsmc_core::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Builds an instance of `frsmc.errors.<class>(message, **attrs)`. If the Python package
/// cannot be imported (the native module used on its own), falls back to `ValueError`.
fn make(py: Python<'_>, class: &str, message: &str, attrs: &Bound<'_, PyDict>) -> PyErr {
    let built =
        py.import("frsmc.errors").and_then(|m| m.getattr(class)).and_then(|cls| cls.call((message,), Some(attrs)));
    match built {
        Ok(inst) => PyErr::from_value(inst),
        Err(_) => PyValueError::new_err(message.to_string()),
    }
}

/// A `frsmc.ConfigError` naming `field`.
pub(crate) fn config_error(py: Python<'_>, message: &str, field: &str) -> PyErr {
    let attrs = PyDict::new(py);
    if let Err(e) = attrs.set_item("field", field) {
        return e;
    }
    make(py, "ConfigError", message, &attrs)
}

/// The exception for a core error.
pub(crate) fn core_error(py: Python<'_>, err: &Error) -> PyErr {
    let message = err.to_string();
    let attrs = PyDict::new(py);
    let class = match err {
        // Raised only when the hook saw no Python signal (the binding raises the signal's own
        // exception otherwise): still the user's interrupt.
        Error::Interrupted { .. } => return PyKeyboardInterrupt::new_err(message),
        Error::Invalid { .. } | Error::Shape { .. } | Error::TooLarge { .. } | Error::OutOfMemory { .. } => {
            if let Err(e) = attrs.set_item("field", err.field()) {
                return e;
            }
            "ConfigError"
        }
        Error::Diverged { t, state, .. } => {
            if let Err(e) = attrs.set_item("t", *t).and_then(|()| attrs.set_item("state", state.clone())) {
                return e;
            }
            "DivergenceError"
        }
    };
    make(py, class, &message, &attrs)
}
