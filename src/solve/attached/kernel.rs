//! One step's transition in the form the integration loop wants: the columns of Φ, Γ₀ and Γ₁
//! and the rows of E as state vectors, which are fixed-size arrays for the usual state sizes
//! so that every loop over a state has a length known at compile time and unrolls.

use super::system::Transition;
use nalgebra::DMatrix;

/// A state vector: `[f64; N]` for the sizes [`super::integrate`] specialises, `Vec<f64>`
/// for any other.
pub trait Vector: Clone {
    fn zeros(len: usize) -> Self;
    fn slice(&self) -> &[f64];
    fn slice_mut(&mut self) -> &mut [f64];
}

impl<const N: usize> Vector for [f64; N] {
    fn zeros(len: usize) -> Self {
        debug_assert_eq!(len, N);
        [0.0; N]
    }
    fn slice(&self) -> &[f64] {
        self
    }
    fn slice_mut(&mut self) -> &mut [f64] {
        self
    }
}

impl Vector for Vec<f64> {
    fn zeros(len: usize) -> Self {
        vec![0.0; len]
    }
    fn slice(&self) -> &[f64] {
        self
    }
    fn slice_mut(&mut self) -> &mut [f64] {
        self
    }
}

/// y += a x.
pub fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * x;
    }
}

/// Σ a_k b_k.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// A transition and the acceleration rows, by columns.
#[derive(Debug, Clone)]
pub struct Kernel<X> {
    /// Φ[:, c] per state component c.
    phi: Vec<X>,
    /// Γ₀[:, j] and Γ₁[:, j] per mode j.
    g0: Vec<X>,
    g1: Vec<X>,
    /// E_j, the row giving q̈_j, per mode.
    accel: Vec<X>,
    /// D = E Γ₁ + I, row-major.
    pub d: Vec<f64>,
}

impl<X: Vector> Kernel<X> {
    /// The kernel of `transition`, with `accel` = E.
    pub fn new(transition: &Transition, accel: &DMatrix<f64>) -> Self {
        let columns = |m: &DMatrix<f64>| -> Vec<X> {
            (m.column_iter())
                .map(|c| {
                    let mut x = X::zeros(c.len());
                    x.slice_mut()
                        .iter_mut()
                        .zip(c.iter())
                        .for_each(|(x, c)| *x = *c);
                    x
                })
                .collect()
        };
        Kernel {
            phi: columns(&transition.phi),
            g0: columns(&transition.g0),
            g1: columns(&transition.g1),
            accel: columns(&accel.transpose()),
            d: transition.d.transpose().as_slice().to_vec(),
        }
    }

    /// Number of modes m.
    pub fn modes(&self) -> usize {
        self.g0.len()
    }

    /// Φ x + Γ₀ g: the end of the step before the forces there.
    #[inline]
    pub fn base(&self, x: &X, g: &[f64]) -> X {
        let size = x.slice().len();
        let mut out = X::zeros(size);
        let o = out.slice_mut();
        for (column, &xc) in self.phi[..size].iter().zip(x.slice()) {
            axpy(xc, &column.slice()[..size], o);
        }
        for (column, &gj) in self.g0.iter().zip(g) {
            axpy(gj, &column.slice()[..size], o);
        }
        out
    }

    /// x += Γ₁ g.
    #[inline]
    pub fn finish(&self, g: &[f64], x: &mut X) {
        let o = x.slice_mut();
        let size = o.len();
        for (column, &gj) in self.g1.iter().zip(g) {
            axpy(gj, &column.slice()[..size], o);
        }
    }

    /// out_j = g_j + E_j · x.
    #[inline]
    pub fn accelerations(&self, x: &X, g: &[f64], out: &mut [f64]) {
        let x = x.slice();
        for ((o, row), g) in out.iter_mut().zip(&self.accel).zip(g) {
            *o = g + dot(&row.slice()[..x.len()], x);
        }
    }
}

impl<const S: usize> Kernel<[f64; S]> {
    /// Carries the state `x` through the steps of a run under the modal forces `forces` (m
    /// values per node, from the run's first node to its last), writing the state and the
    /// modal accelerations at each node after the first to `states` and `accelerations` (S
    /// and m values per node): the loop of a run without bodies, whole in registers.
    pub fn advance(
        &self,
        x: &mut [f64; S],
        (states, accelerations): (&mut [f64], &mut [f64]),
        forces: &[f64],
    ) {
        let m = self.modes();
        let phi: [[f64; S]; S] = self.phi[..S].try_into().expect("S columns");
        let nodes = (states.chunks_exact_mut(S))
            .zip(accelerations.chunks_exact_mut(m))
            // (With no modes, m = 0, there are no forces and the state stays at rest.)
            .zip(forces.windows(2 * m.max(1)).step_by(m.max(1)));
        for ((state, acceleration), pair) in nodes {
            let (now, then) = pair.split_at(m);
            let mut next = [0.0; S];
            for (column, &xc) in phi.iter().zip(x.iter()) {
                for (o, p) in next.iter_mut().zip(column) {
                    *o += p * xc;
                }
            }
            for ((g0, g1), (&now, &then)) in self.g0.iter().zip(&self.g1).zip(now.iter().zip(then))
            {
                for ((o, a), b) in next.iter_mut().zip(g0).zip(g1) {
                    *o += a * now + b * then;
                }
            }
            state.copy_from_slice(&next);
            for ((out, e), &force) in acceleration.iter_mut().zip(&self.accel).zip(then) {
                *out = force + (0..S).map(|c| e[c] * next[c]).sum::<f64>();
            }
            *x = next;
        }
    }
}
