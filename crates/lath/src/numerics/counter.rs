//! The budget of a solver's search: Newton iterations and solves counted over every attempt,
//! with the best residual seen, for the report of a search that fails.

use crate::numerics::newton::Solved;

/// Newton iterations and solves over all attempts of one search, and the best residuals.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Counter {
    /// Newton iterations, converged or not.
    pub iterations: usize,
    /// Solves counted by [`Counter::take`].
    pub solves: usize,
    /// The smallest final residual of any solve (0 before the first).
    pub best_residual: f64,
    /// The smallest final residual of a solve that failed (0 before the first failure).
    pub best_failed: f64,
}

impl Counter {
    /// Counts one solve, `Ok` converged or `Err((iterations, residual))` failed, and passes on
    /// the converged state.
    pub fn take(&mut self, r: Result<Solved, (usize, f64)>) -> Option<Vec<f64>> {
        self.solves += 1;
        let (it, res, z) = match r {
            Ok(n) => (n.iterations, n.residual, Some(n.z)),
            Err((it, res)) => {
                self.best_failed = smaller(self.best_failed, res);
                (it, res, None)
            }
        };
        self.iterations += it;
        self.best_residual = smaller(self.best_residual, res);
        z
    }
}

/// `res` where `best` is unset (0) or larger, else `best`.
fn smaller(best: f64, res: f64) -> f64 {
    if best == 0.0 || res < best {
        res
    } else {
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_solves_and_best_residuals() {
        let mut c = Counter::default();
        let done = Solved {
            iterations: 3,
            residual: 1e-14,
            z: vec![1.0],
        };
        assert_eq!(c.take(Err((5, 1e-3))), None);
        assert_eq!(c.take(Ok(done)), Some(vec![1.0]));
        assert_eq!(c.take(Err((2, 1e-2))), None);
        assert_eq!((c.iterations, c.solves), (10, 3));
        assert_eq!((c.best_residual, c.best_failed), (1e-14, 1e-3));
    }
}
