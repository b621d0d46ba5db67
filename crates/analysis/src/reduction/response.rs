//! Frequency responses of the reduction's models: the benchmark's in double-double (where
//! double precision cancels at high frequency), the balanced models' in double precision
//! (balanced, their entries are of like size).

use super::balanced::DdModel;
use ewb_models::numerics::double_double::DdComplex;
use nalgebra::{Complex, DMatrix};
use twofloat::TwoFloat;

/// A reduced model in double precision, for its frequency response.
pub struct Small {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl Small {
    pub fn new(m: &DdModel) -> Small {
        Small {
            a: m.a.to_f64(),
            b: m.b.to_f64(),
            c: m.c.to_f64(),
            d: m.d.to_f64(),
        }
    }

    /// C (jwI - A)^-1 B + D of every output (Gaussian elimination, partial pivoting).
    pub fn response(&self, omega: f64) -> Vec<Complex<f64>> {
        let n = self.a.nrows();
        let mut k: Vec<Complex<f64>> = (0..n * n)
            .map(|e| {
                let (i, j) = (e / n, e % n);
                Complex::new(-self.a[(i, j)], if i == j { omega } else { 0.0 })
            })
            .collect();
        let mut x: Vec<Complex<f64>> = (0..n).map(|i| Complex::new(self.b[(i, 0)], 0.0)).collect();
        for col in 0..n {
            let pivot = (col..n)
                .max_by(|&i, &j| {
                    k[i * n + col]
                        .norm_sqr()
                        .total_cmp(&k[j * n + col].norm_sqr())
                })
                .unwrap_or(col);
            if pivot != col {
                for j in 0..n {
                    k.swap(col * n + j, pivot * n + j);
                }
                x.swap(col, pivot);
            }
            let inverse = Complex::new(1.0, 0.0) / k[col * n + col];
            for i in col + 1..n {
                let f = k[i * n + col] * inverse;
                for j in col + 1..n {
                    let t = k[col * n + j];
                    k[i * n + j] -= f * t;
                }
                let t = x[col];
                x[i] -= f * t;
            }
        }
        for row in (0..n).rev() {
            let s = (row + 1..n).fold(x[row], |acc, j| acc - k[row * n + j] * x[j]);
            x[row] = s / k[row * n + row];
        }
        (0..self.c.nrows())
            .map(|i| {
                (0..n).fold(Complex::new(self.d[(i, 0)], 0.0), |acc, j| {
                    acc + self.c[(i, j)] * x[j]
                })
            })
            .collect()
    }
}

/// C (jwI - A)^-1 B + D of every output, in double-double (Gaussian elimination with
/// partial pivoting): the balanced models' entries are of like size, so no digit is lost to
/// scaling.
pub fn response(m: &DdModel, omega: f64) -> Vec<DdComplex> {
    let n = m.order();
    let mut k = vec![DdComplex::real(0.0); n * n];
    let mut x = vec![DdComplex::real(0.0); n];
    for i in 0..n {
        for j in 0..n {
            k[i * n + j] = DdComplex {
                re: -m.a[(i, j)],
                im: TwoFloat::from(0.0),
            };
        }
        k[i * n + i].im = TwoFloat::from(omega);
        x[i] = DdComplex {
            re: m.b[(i, 0)],
            im: TwoFloat::from(0.0),
        };
    }
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| {
                k[i * n + col]
                    .norm_sqr()
                    .total_cmp(&k[j * n + col].norm_sqr())
            })
            .unwrap_or(col);
        if pivot != col {
            for j in 0..n {
                k.swap(col * n + j, pivot * n + j);
            }
            x.swap(col, pivot);
        }
        let inverse = DdComplex::real(1.0) / k[col * n + col];
        for i in col + 1..n {
            let f = k[i * n + col] * inverse;
            for j in col + 1..n {
                k[i * n + j] = k[i * n + j] - f * k[col * n + j];
            }
            x[i] = x[i] - f * x[col];
        }
    }
    for row in (0..n).rev() {
        let s = (row + 1..n).fold(x[row], |acc, j| acc - k[row * n + j] * x[j]);
        x[row] = s / k[row * n + row];
    }
    (0..m.c.rows)
        .map(|i| {
            (0..n).fold(
                DdComplex {
                    re: m.d[(i, 0)],
                    im: TwoFloat::from(0.0),
                },
                |acc, j| {
                    acc + DdComplex {
                        re: m.c[(i, j)],
                        im: TwoFloat::from(0.0),
                    } * x[j]
                },
            )
        })
        .collect()
}
