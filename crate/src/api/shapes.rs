//! The JSON shapes the reports share: complex numbers, and matrices as rows.

use crate::error::Error;
use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ComplexNumber {
    pub re: f64,
    pub im: f64,
}

impl From<Complex<f64>> for ComplexNumber {
    fn from(z: Complex<f64>) -> Self {
        ComplexNumber { re: z.re, im: z.im }
    }
}

/// Row-major nested vectors from a matrix, as JSON writes matrices.
pub fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// A matrix from row-major nested vectors, checked rectangular and finite.
pub fn matrix(name: &str, rows: &[Vec<f64>]) -> Result<DMatrix<f64>, Error> {
    let ncols = rows.first().map_or(0, Vec::len);
    if rows.is_empty() || ncols == 0 {
        return Err(Error::invalid(name, "must be a non-empty matrix"));
    }
    if rows.iter().any(|r| r.len() != ncols) {
        return Err(Error::invalid(name, "rows have different lengths"));
    }
    if rows.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Error::invalid(name, "has a non-finite entry"));
    }
    Ok(DMatrix::from_row_iterator(
        rows.len(),
        ncols,
        rows.iter().flatten().copied(),
    ))
}
