//! The optimisers, behind one ask/tell trait ([`Optimiser`]), in the unit cube `[0, 1]^d`.
//!
//! - [`Cmaes`]: CMA-ES after Hansen's `purecma` (N. Hansen, "The CMA Evolution Strategy: A
//!   Tutorial", arXiv:1604.00772, and `purecma.py`): weighted recombination, cumulative step-size
//!   adaptation, rank-one and rank-mu covariance updates. Bounds by reflection: a sample `y` of
//!   the unbounded search distribution is evaluated at its mirror image in the cube (`y mod 2`,
//!   folded at 1), and the update is made with `y` itself, so CMA-ES minimises the periodic
//!   extension of the objective and is never biased towards the faces.
//! - [`NelderMead`]: the simplex method (Nelder and Mead 1965; coefficients 1, 2, 1/2, 1/2),
//!   one point at a time after the initial simplex; points are clamped to the cube.
//!
//! Both are seeded from ChaCha8 (as the sweeps' draws) and deterministic: the same seed and the
//! same told values give the same points.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An optimiser in the unit cube: [`ask`](Optimiser::ask) gives a generation of points,
/// [`tell`](Optimiser::tell) takes their objective values in the same order (lower is better).
pub trait Optimiser {
    /// The next generation's points, each in `[0, 1]^d`.
    fn ask(&mut self) -> Vec<Vec<f64>>;
    /// The objective values of the last [`ask`](Optimiser::ask)'s points, in order.
    fn tell(&mut self, values: &[f64]);
}

/// `y` folded into [0, 1] by reflection at the faces.
pub fn reflect(y: f64) -> f64 {
    let r = y.rem_euclid(2.0);
    if r > 1.0 { 2.0 - r } else { r }
}

/// A standard normal draw (Box–Muller, as the sweeps' normal distribution).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// CMA-ES (see the module documentation).
#[derive(Clone, Debug)]
pub struct Cmaes {
    rng: ChaCha8Rng,
    lambda: usize,
    weights: Vec<f64>,
    mueff: f64,
    cc: f64,
    cs: f64,
    c1: f64,
    cmu: f64,
    damps: f64,
    chi_n: f64,
    mean: DVector<f64>,
    sigma: f64,
    c: DMatrix<f64>,
    pc: DVector<f64>,
    ps: DVector<f64>,
    b: DMatrix<f64>,
    d: DVector<f64>,
    generation: u32,
    /// The last generation's unbounded samples.
    asked: Vec<DVector<f64>>,
}

impl Cmaes {
    /// The default population for `dim` keys: `4 + floor(3 ln dim)`.
    pub fn default_population(dim: usize) -> usize {
        4 + (3.0 * (dim.max(1) as f64).ln()).floor() as usize
    }

    /// CMA-ES from `start` (in the unit cube) with step size `sigma`, `population` samples per
    /// generation, seeded with `seed`.
    pub fn new(start: &[f64], sigma: f64, population: usize, seed: u64) -> Self {
        let n = start.len();
        let nf = n as f64;
        let lambda = population.max(2);
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - ((i + 1) as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0).powi(2) + mueff));
        let damps = 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(0);
        Self {
            rng,
            lambda,
            weights,
            mueff,
            cc,
            cs,
            c1,
            cmu,
            damps,
            chi_n,
            mean: DVector::from_column_slice(start),
            sigma,
            c: DMatrix::identity(n, n),
            pc: DVector::zeros(n),
            ps: DVector::zeros(n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            generation: 0,
            asked: Vec::new(),
        }
    }

    /// The current step size.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
}

impl Optimiser for Cmaes {
    fn ask(&mut self) -> Vec<Vec<f64>> {
        let n = self.mean.len();
        self.asked = (0..self.lambda)
            .map(|_| {
                let z = DVector::from_iterator(n, (0..n).map(|_| gaussian(&mut self.rng)));
                let y = &self.b * z.component_mul(&self.d);
                &self.mean + y * self.sigma
            })
            .collect();
        self.asked
            .iter()
            .map(|x| x.iter().map(|&v| reflect(v)).collect())
            .collect()
    }

    fn tell(&mut self, values: &[f64]) {
        let n = self.mean.len();
        let mut order: Vec<usize> = (0..self.asked.len().min(values.len())).collect();
        // Ties keep the asking order: the ranking, and so the run, is deterministic.
        order.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
        let old = self.mean.clone();
        let mut mean = DVector::zeros(n);
        for (w, &k) in self.weights.iter().zip(&order) {
            mean += &self.asked[k] * *w;
        }
        self.mean = mean;
        let y_w = (&self.mean - &old) / self.sigma;
        // C^(-1/2) = B D^-1 B^T.
        let inv_d = self.d.map(|v| 1.0 / v);
        let c_inv_sqrt_y = &self.b * (self.b.transpose() * &y_w).component_mul(&inv_d);
        self.ps = &self.ps * (1.0 - self.cs)
            + c_inv_sqrt_y * (self.cs * (2.0 - self.cs) * self.mueff).sqrt();
        self.generation += 1;
        let ps_norm = self.ps.norm();
        let hsig =
            ps_norm / (1.0 - (1.0 - self.cs).powi(2 * self.generation as i32)).sqrt() / self.chi_n
                < 1.4 + 2.0 / (n as f64 + 1.0);
        let h = if hsig { 1.0 } else { 0.0 };
        self.pc = &self.pc * (1.0 - self.cc)
            + &y_w * (h * (self.cc * (2.0 - self.cc) * self.mueff).sqrt());
        let mut rank_mu = DMatrix::zeros(n, n);
        for (w, &k) in self.weights.iter().zip(&order) {
            let y = (&self.asked[k] - &old) / self.sigma;
            rank_mu += &y * y.transpose() * *w;
        }
        let keep = 1.0 - self.c1 - self.cmu + (1.0 - h) * self.c1 * self.cc * (2.0 - self.cc);
        self.c = &self.c * keep + &self.pc * self.pc.transpose() * self.c1 + rank_mu * self.cmu;
        // Symmetric by construction; kept exactly so against rounding.
        self.c = (&self.c + self.c.transpose()) * 0.5;
        self.sigma *= ((self.cs / self.damps) * (ps_norm / self.chi_n - 1.0))
            .min(1.0)
            .exp();
        let eigen = SymmetricEigen::new(self.c.clone());
        // A covariance rounded to a non-positive eigenvalue is restarted from the identity.
        if eigen.eigenvalues.iter().all(|&v| v > 0.0 && v.is_finite()) {
            self.d = eigen.eigenvalues.map(f64::sqrt);
            self.b = eigen.eigenvectors;
        } else {
            self.c = DMatrix::identity(n, n);
            self.b = DMatrix::identity(n, n);
            self.d = DVector::from_element(n, 1.0);
        }
        if !self.sigma.is_finite() || self.sigma <= 0.0 {
            self.sigma = 1e-12;
        }
    }
}

/// What the simplex method waits for.
#[derive(Clone, Debug, PartialEq)]
enum Phase {
    /// The initial simplex's values.
    Initial,
    /// The reflected point's value.
    Reflect,
    /// The expanded point's (with the reflected point and its value).
    Expand(Vec<f64>, f64),
    /// The contracted point's (with the reflected value; `true`: outside).
    Contract(f64, bool),
    /// The shrunk vertices' values.
    Shrink,
}

/// Nelder–Mead (see the module documentation).
#[derive(Clone, Debug)]
pub struct NelderMead {
    simplex: Vec<Vec<f64>>,
    values: Vec<f64>,
    phase: Phase,
    asked: Vec<Vec<f64>>,
}

impl NelderMead {
    /// The simplex from `start`: vertex `i + 1` moves key `i` by `step` (up or down by a
    /// ChaCha8 coin of `seed`, down if up leaves the cube).
    pub fn new(start: &[f64], step: f64, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut simplex = vec![start.to_vec()];
        for i in 0..start.len() {
            let mut v = start.to_vec();
            let up = rng.random::<bool>();
            let moved = if up { v[i] + step } else { v[i] - step };
            v[i] = if (0.0..=1.0).contains(&moved) {
                moved
            } else if up {
                v[i] - step
            } else {
                v[i] + step
            }
            .clamp(0.0, 1.0);
            simplex.push(v);
        }
        Self {
            simplex,
            values: Vec::new(),
            phase: Phase::Initial,
            asked: Vec::new(),
        }
    }

    fn order(&mut self) {
        let mut idx: Vec<usize> = (0..self.simplex.len()).collect();
        idx.sort_by(|&a, &b| self.values[a].total_cmp(&self.values[b]).then(a.cmp(&b)));
        self.simplex = idx.iter().map(|&i| self.simplex[i].clone()).collect();
        self.values = idx.iter().map(|&i| self.values[i]).collect();
    }

    fn centroid(&self) -> Vec<f64> {
        let n = self.simplex.len() - 1;
        (0..self.simplex[0].len())
            .map(|j| self.simplex[..n].iter().map(|v| v[j]).sum::<f64>() / n as f64)
            .collect()
    }

    /// `c + t (p - c)`, clamped to the cube.
    fn along(c: &[f64], p: &[f64], t: f64) -> Vec<f64> {
        c.iter()
            .zip(p)
            .map(|(c, p)| (c + t * (p - c)).clamp(0.0, 1.0))
            .collect()
    }

    fn replace_worst(&mut self, point: Vec<f64>, value: f64) {
        let last = self.simplex.len() - 1;
        self.simplex[last] = point;
        self.values[last] = value;
    }
}

impl Optimiser for NelderMead {
    fn ask(&mut self) -> Vec<Vec<f64>> {
        self.asked = match &self.phase {
            Phase::Initial => self.simplex.clone(),
            Phase::Shrink => self.simplex[1..].to_vec(),
            Phase::Reflect => {
                self.order();
                let c = self.centroid();
                vec![Self::along(
                    &c,
                    self.simplex.last().expect("d + 1 vertices"),
                    -1.0,
                )]
            }
            Phase::Expand(..) | Phase::Contract(..) => self.asked.clone(),
        };
        self.asked.clone()
    }

    fn tell(&mut self, values: &[f64]) {
        let n = self.simplex.len() - 1;
        match std::mem::replace(&mut self.phase, Phase::Reflect) {
            Phase::Initial => self.values = values.to_vec(),
            Phase::Shrink => self.values[1..].copy_from_slice(values),
            Phase::Reflect => {
                let (xr, fr) = (self.asked[0].clone(), values[0]);
                let c = self.centroid();
                if fr < self.values[0] {
                    self.asked = vec![Self::along(&c, &xr, 2.0)];
                    self.phase = Phase::Expand(xr, fr);
                } else if fr < self.values[n - 1] {
                    self.replace_worst(xr, fr);
                } else {
                    let outside = fr < self.values[n];
                    let toward = if outside { &xr } else { &self.simplex[n] };
                    self.asked = vec![Self::along(&c, toward, 0.5)];
                    self.phase = Phase::Contract(fr, outside);
                }
            }
            Phase::Expand(xr, fr) => {
                if values[0] < fr {
                    let xe = self.asked[0].clone();
                    self.replace_worst(xe, values[0]);
                } else {
                    self.replace_worst(xr, fr);
                }
            }
            Phase::Contract(fr, outside) => {
                let bar = if outside { fr } else { self.values[n] };
                if values[0] < bar {
                    let xc = self.asked[0].clone();
                    self.replace_worst(xc, values[0]);
                } else {
                    let best = self.simplex[0].clone();
                    for v in &mut self.simplex[1..] {
                        *v = Self::along(&best, v, 0.5);
                    }
                    self.phase = Phase::Shrink;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `gaussian` draws a standard normal: over N draws the sample mean has standard error
    /// `1/sqrt(N)`, the sample variance `sqrt(2/N)` (the variance of `s^2` for a normal is
    /// `2/(N-1)`), and the fraction beyond 2 in magnitude, `p = 2 (1 - Phi(2)) = 0.0455`, has
    /// `sqrt(p (1 - p) / N)`; each must fall within 5 standard errors (a false alarm about once
    /// in 1.7 million seeds). A draw of the wrong angle (`2/pi u2` for `2 pi u2`) makes every
    /// cosine positive, and the mean about 1.17.
    #[test]
    fn gaussian_has_the_moments_and_tails_of_a_standard_normal() {
        const N: usize = 200_000;
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let z: Vec<f64> = (0..N).map(|_| gaussian(&mut rng)).collect();
        let n = N as f64;
        let mean = z.iter().sum::<f64>() / n;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let tail = z.iter().filter(|x| x.abs() > 2.0).count() as f64 / n;
        let p = 0.045_500_263_896_358_4; // 2 (1 - Phi(2)) = erfc(sqrt 2)
        assert!(mean.abs() < 5.0 / n.sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 5.0 * (2.0 / n).sqrt(), "variance {var}");
        assert!(
            (tail - p).abs() < 5.0 * (p * (1.0 - p) / n).sqrt(),
            "P(|z| > 2) = {tail}, expected {p}"
        );
        // Symmetric: as many draws below zero as above, within 5 standard errors.
        let below = z.iter().filter(|&&x| x < 0.0).count() as f64 / n;
        assert!(
            (below - 0.5).abs() < 5.0 * (0.25 / n).sqrt(),
            "P(z < 0) = {below}"
        );
    }

    /// A shifted, ill-conditioned quadratic with its minimum 0 at `(0.3, 0.7, 0.55)`.
    fn ellipsoid(x: &[f64]) -> f64 {
        let centre = [0.3, 0.7, 0.55];
        x.iter()
            .zip(centre)
            .enumerate()
            .map(|(i, (x, c))| 10f64.powi(i as i32) * (x - c).powi(2))
            .sum()
    }

    fn minimise(opt: &mut dyn Optimiser, budget: usize) -> (f64, Vec<Vec<f64>>) {
        let (mut best, mut seen, mut all) = (f64::INFINITY, 0, Vec::new());
        while seen < budget {
            let points = opt.ask();
            assert!(points.iter().flatten().all(|v| (0.0..=1.0).contains(v)));
            let values: Vec<f64> = points.iter().map(|p| ellipsoid(p)).collect();
            seen += values.len();
            best = values.iter().copied().fold(best, f64::min);
            all.extend(points);
            opt.tell(&values);
        }
        (best, all)
    }

    #[test]
    fn both_optimisers_find_a_quadratics_minimum_and_repeat_themselves() {
        let start = [0.9, 0.1, 0.2];
        let (best, points) = minimise(&mut Cmaes::new(&start, 0.25, 8, 5), 800);
        assert!(best < 1e-8, "CMA-ES reached {best}");
        let (_, again) = minimise(&mut Cmaes::new(&start, 0.25, 8, 5), 800);
        assert_eq!(points, again);
        let (_, other) = minimise(&mut Cmaes::new(&start, 0.25, 8, 6), 800);
        assert_ne!(points, other);
        let (best, points) = minimise(&mut NelderMead::new(&start, 0.2, 5), 800);
        assert!(best < 1e-8, "Nelder-Mead reached {best}");
        assert_eq!(
            points,
            minimise(&mut NelderMead::new(&start, 0.2, 5), 800).1
        );
    }

    #[test]
    fn a_minimum_on_a_face_is_reached_through_the_reflection() {
        // x0 is best at 0, below the cube: the reflected samples must still crowd at the face.
        let f = |x: &[f64]| x[0] + (x[1] - 0.5).powi(2);
        let mut opt = Cmaes::new(&[0.5, 0.5], 0.3, 6, 1);
        let mut best = f64::INFINITY;
        for _ in 0..100 {
            let points = opt.ask();
            let values: Vec<f64> = points.iter().map(|p| f(p)).collect();
            best = values.iter().copied().fold(best, f64::min);
            opt.tell(&values);
        }
        assert!(best < 1e-6, "{best}");
        assert_eq!(reflect(-0.25), 0.25);
        assert_eq!(reflect(1.25), 0.75);
        assert_eq!(reflect(2.5), 0.5);
        assert_eq!(reflect(0.4), 0.4);
    }
}
