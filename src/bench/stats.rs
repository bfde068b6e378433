//! Order statistics of a set of timings.

#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Stats {
    pub median_ms: f64,
    pub min_ms: f64,
    pub p95_ms: f64,
    pub mean_ms: f64,
    pub samples: usize,
}

impl Stats {
    pub fn of(values: &[f64]) -> Stats {
        if values.is_empty() {
            return Stats::default();
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let pick = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        Stats {
            median_ms: if v.len() % 2 == 1 { v[v.len() / 2] } else { (v[v.len() / 2 - 1] + v[v.len() / 2]) * 0.5 },
            min_ms: v[0],
            p95_ms: pick(0.95),
            mean_ms: v.iter().sum::<f64>() / v.len() as f64,
            samples: v.len(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_statistics() {
        let s = Stats::of(&[5.0, 1.0, 3.0, 2.0, 4.0]);
        assert_eq!((s.median_ms, s.min_ms, s.p95_ms, s.mean_ms), (3.0, 1.0, 5.0, 3.0));
        assert_eq!(Stats::of(&[1.0, 2.0]).median_ms, 1.5);
    }
}
