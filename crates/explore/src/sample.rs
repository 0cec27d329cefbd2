//! Points in the unit cube: the full grid's index arithmetic, Latin hypercube samples
//! and Sobol points (Joe–Kuo direction numbers), all deterministic given a seed.

/// SplitMix64 (Steele, Lea & Flood 2014): a small, fast generator whose stream is fixed
/// by its seed on every platform and in every version of this crate.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), 53 random bits.
    pub(crate) fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in [0, n) (n > 0), by rejection (no modulo bias).
    pub(crate) fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let r = self.next_u64();
            if r < zone {
                return r % n;
            }
        }
    }
}

/// Latin hypercube sample of `n` points in `dims` dimensions: in every dimension each
/// of the n strata [k/n, (k+1)/n) holds exactly one point, placed uniformly inside it.
/// Flat, point-major: coordinate j of point i is `points[i·dims + j]`.
pub(crate) fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64::new(seed);
    let mut points = vec![0.0; n * dims];
    let mut strata: Vec<u32> = Vec::new();
    for j in 0..dims {
        strata.clear();
        strata.extend(0..n as u32);
        // Fisher–Yates.
        for i in (1..n).rev() {
            let k = rng.below(i as u64 + 1) as usize;
            strata.swap(i, k);
        }
        for (i, &st) in strata.iter().enumerate() {
            points[i * dims + j] = (f64::from(st) + rng.next_f64()) / n as f64;
        }
    }
    points
}

/// Joe & Kuo's direction numbers (new-joe-kuo-6.21201) for dimensions 2 to 32, each as
/// (degree s, coefficients a, initial m_1 … m_s); dimension 1 is van der Corput.
const JOE_KUO: [(u32, u32, &[u32]); 31] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
    (5, 11, &[1, 1, 5, 1, 1]),
    (5, 13, &[1, 1, 1, 3, 11]),
    (5, 14, &[1, 3, 5, 5, 31]),
    (6, 1, &[1, 3, 3, 9, 7, 49]),
    (6, 13, &[1, 1, 1, 15, 21, 21]),
    (6, 16, &[1, 3, 1, 13, 27, 49]),
    (6, 19, &[1, 1, 1, 15, 7, 5]),
    (6, 22, &[1, 3, 1, 15, 13, 25]),
    (6, 25, &[1, 1, 5, 5, 19, 61]),
    (7, 1, &[1, 3, 7, 11, 23, 15, 103]),
    (7, 4, &[1, 3, 7, 13, 13, 15, 69]),
    (7, 7, &[1, 1, 3, 13, 7, 35, 63]),
    (7, 8, &[1, 3, 5, 9, 1, 25, 53]),
    (7, 14, &[1, 3, 1, 13, 9, 35, 107]),
    (7, 19, &[1, 3, 1, 5, 27, 61, 31]),
    (7, 21, &[1, 1, 5, 11, 19, 41, 61]),
    (7, 28, &[1, 3, 5, 3, 3, 13, 69]),
    (7, 31, &[1, 1, 7, 13, 1, 19, 1]),
    (7, 32, &[1, 3, 7, 5, 13, 19, 59]),
    (7, 37, &[1, 1, 3, 9, 25, 29, 41]),
    (7, 41, &[1, 3, 5, 13, 23, 1, 55]),
    (7, 42, &[1, 3, 7, 3, 13, 59, 17]),
];

/// Most dimensions a Sobol sample can have.
pub const SOBOL_MAX_DIMS: usize = JOE_KUO.len() + 1;

/// Bits of the Sobol integers (at most 2³² points).
const BITS: usize = 32;

/// Direction integers v_k (k = 1 … 32, scaled by 2³²) of dimension `dim` (0-based).
fn directions(dim: usize) -> [u32; BITS] {
    let mut v = [0u32; BITS];
    if dim == 0 {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 1 << (BITS - 1 - k);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[dim - 1];
    let s = s as usize;
    for k in 0..s.min(BITS) {
        v[k] = m[k] << (BITS - 1 - k);
    }
    for k in s..BITS {
        let mut x = v[k - s] ^ (v[k - s] >> s);
        for l in 1..s {
            if (a >> (s - 1 - l)) & 1 == 1 {
                x ^= v[k - l];
            }
        }
        v[k] = x;
    }
    v
}

/// A Sobol sequence in `dims` ≤ [`SOBOL_MAX_DIMS`] dimensions (Gray-code order,
/// starting at the origin), each coordinate XOR-ed with a random digital shift drawn
/// from `seed` when one is given (a shift keeps the net's stratification). Point i is
/// computed from i alone — the XOR of the direction integers of the set bits of the
/// Gray code i ⊕ (i >> 1) — so a sweep holds no table of its points.
#[derive(Debug, Clone)]
pub(crate) struct Sobol {
    dirs: Vec<[u32; BITS]>,
    shift: Vec<u32>,
}

impl Sobol {
    pub(crate) fn new(dims: usize, seed: Option<u64>) -> Self {
        assert!(
            dims <= SOBOL_MAX_DIMS,
            "at most {SOBOL_MAX_DIMS} Sobol dimensions"
        );
        let dirs: Vec<[u32; BITS]> = (0..dims).map(directions).collect();
        let shift: Vec<u32> = match seed {
            Some(s) => {
                let mut rng = SplitMix64::new(s);
                (0..dims).map(|_| (rng.next_u64() >> 32) as u32).collect()
            }
            None => vec![0; dims],
        };
        Self { dirs, shift }
    }

    /// Point `i` (< 2³²).
    pub(crate) fn point(&self, i: usize) -> Vec<f64> {
        let gray = i ^ (i >> 1);
        let scale = 1.0 / (1u64 << BITS) as f64;
        self.dirs
            .iter()
            .zip(&self.shift)
            .map(|(d, &sj)| {
                let mut x = 0u32;
                let mut g = gray;
                while g != 0 {
                    let b = g.trailing_zeros() as usize;
                    x ^= d[b];
                    g &= g - 1;
                }
                f64::from(x ^ sj) * scale
            })
            .collect()
    }
}

/// The first `n` points of the unscrambled Sobol sequence in `dims` ≤
/// [`SOBOL_MAX_DIMS`] dimensions, in [0, 1)^dims (the first is the origin).
pub fn sobol_points(n: usize, dims: usize) -> Vec<Vec<f64>> {
    sobol(n, dims, None)
}

/// The first `n` points of [`Sobol`].
pub(crate) fn sobol(n: usize, dims: usize, seed: Option<u64>) -> Vec<Vec<f64>> {
    let s = Sobol::new(dims, seed);
    (0..n).map(|i| s.point(i)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sobol_first_points_of_two_dimensions() {
        let p = sobol(4, 2, None);
        assert_eq!(
            p,
            vec![
                vec![0.0, 0.0],
                vec![0.5, 0.5],
                vec![0.75, 0.25],
                vec![0.25, 0.75]
            ]
        );
    }

    /// Every dimension of the first 2^k points puts exactly one point in each interval
    /// [j/2^k, (j+1)/2^k): the one-dimensional projections are (0, k, 1)-nets.
    #[test]
    fn sobol_projections_are_stratified() {
        let k = 8;
        let n = 1 << k;
        let p = sobol(n, SOBOL_MAX_DIMS, Some(7));
        for j in 0..SOBOL_MAX_DIMS {
            let mut seen = vec![false; n];
            for q in &p {
                let cell = (q[j] * n as f64) as usize;
                assert!(!seen[cell], "dimension {j}: two points in cell {cell}");
                seen[cell] = true;
            }
        }
    }

    /// Dimensions 2 and 3 together: each of the 4×4 squares of side 1/4 holds one of
    /// the first 16 points (a (0, 4, 2)-net in base 2 for these two dimensions).
    #[test]
    fn sobol_two_dimensional_net() {
        let p = sobol(16, 3, None);
        let mut seen = [[false; 4]; 4];
        for q in &p {
            let (a, b) = ((q[1] * 4.0) as usize, (q[2] * 4.0) as usize);
            assert!(!seen[a][b]);
            seen[a][b] = true;
        }
    }

    /// Computed from the index alone, the points are those of the recurrence
    /// x_i = x_{i−1} ⊕ v_c (c the lowest zero bit of i − 1).
    #[test]
    fn sobol_by_index_is_the_recurrence() {
        let dims = 5;
        let s = Sobol::new(dims, Some(3));
        let mut x = vec![0u32; dims];
        let dirs: Vec<[u32; BITS]> = (0..dims).map(directions).collect();
        for i in 0..5000usize {
            if i > 0 {
                let c = (i - 1).trailing_ones() as usize;
                for (xj, d) in x.iter_mut().zip(&dirs) {
                    *xj ^= d[c];
                }
            }
            let want: Vec<f64> = x
                .iter()
                .zip(&s.shift)
                .map(|(&a, &b)| f64::from(a ^ b) / (1u64 << BITS) as f64)
                .collect();
            assert_eq!(s.point(i), want, "point {i}");
        }
    }

    #[test]
    fn latin_hypercube_is_stratified_and_seeded() {
        let n = 50;
        let flat = latin_hypercube(n, 3, 11);
        let p: Vec<&[f64]> = flat.chunks(3).collect();
        for j in 0..3 {
            let mut cells: Vec<usize> = p.iter().map(|q| (q[j] * n as f64) as usize).collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..n).collect::<Vec<_>>());
        }
        assert_eq!(flat, latin_hypercube(n, 3, 11));
        assert_ne!(flat, latin_hypercube(n, 3, 12));
    }
}
