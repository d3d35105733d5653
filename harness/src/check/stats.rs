//! A kernel's statistics over all its cases, and which cases they keep for the report.

use super::verdict::*;
use serde::Serialize;

/// One case as reports show it.
#[derive(Clone, Debug, Serialize)]
pub struct CaseRecord {
    pub args: Vec<f32>,
    pub gpu: Vec<f32>,
    pub envelope: Vec<(f64, f64)>,
    pub math: Vec<(f64, f64)>,
    pub reference: Vec<(f64, f64)>,
    pub verdict: Verdict,
}

/// Statistics of one kernel over all its cases.
#[derive(Clone, Debug, Serialize, Default)]
pub struct KernelStats {
    pub kernel: String,
    pub signature: String,
    pub domain: String,
    pub budget: f64,
    pub cases: u64,
    /// Cases inside the documented domain, where stability is judged.
    pub in_domain: u64,
    /// Cases outside it whose envelope or intervals are indeterminate: nothing could be judged.
    pub unjudged: u64,
    pub conformance: u64,
    pub correctness: u64,
    pub stability: u64,
    pub nonfinite: u64,
    pub indeterminate: u64,
    pub ulp_max: f64,
    pub ulp_median: f64,
    pub width_max: f64,
    pub width_median: f64,
    /// The worst case: the first failure if there is one, else the largest ULP error.
    pub worst: Option<CaseRecord>,
    /// The first few failing cases.
    pub failures: Vec<CaseRecord>,
    /// For an approximation: its relative distance from the exact kernel (max, median).
    pub approximation: Option<ApproxCost>,
    #[serde(skip)]
    ulps: Vec<f32>,
    #[serde(skip)]
    widths: Vec<f32>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ApproxCost {
    pub exact: String,
    pub rel_error_max: f64,
    pub rel_error_median: f64,
    pub rel_error_p95: f64,
}

pub const KEEP_FAILURES: usize = 8;

/// Which cases statistics keep for the report: the first of the worst, and the first
/// KEEP_FAILURES failures of each severity. `rec` builds a case's record only when it is kept.
pub fn keep<T: Clone>(
    worst: &mut Option<T>,
    failures: &mut Vec<T>,
    verdict: impl Fn(&T) -> &Verdict,
    v: &Verdict,
    rec: impl FnOnce() -> T,
) {
    let worse = match worst {
        None => true,
        Some(w) => v.worse_than(verdict(w)),
    };
    // (counted only for a failure: the kept ones are few, the cases many)
    let keep_failure = !v.pass()
        && failures
            .iter()
            .filter(|f| verdict(f).severity() == v.severity())
            .count()
            < KEEP_FAILURES;
    if worse || keep_failure {
        let r = rec();
        if keep_failure {
            failures.push(r.clone());
        }
        if worse {
            *worst = Some(r);
        }
    }
}

/// The cases of one part of a batch that `keep` may keep, by index: a case the part does not keep
/// cannot be kept by the whole either (the whole's worst so far is at least as bad as the part's,
/// and its failures of a severity at least as many), so offering the whole these, in order, keeps
/// what one pass over every case keeps.
/// Each candidate carries what its case's record needs from the part (`T`), taken when the
/// candidate is offered: the part's results need not outlive it.
pub struct Candidates<T = ()> {
    worst: Option<(usize, Verdict, T)>,
    failures: Vec<(usize, Verdict, T)>,
}

impl<T> Default for Candidates<T> {
    fn default() -> Self {
        Candidates {
            worst: None,
            failures: Vec::new(),
        }
    }
}

impl<T: Clone> Candidates<T> {
    /// Offer case `i`; `payload` runs only when the case becomes a candidate.
    pub fn offer(&mut self, i: usize, v: &Verdict, payload: impl FnOnce() -> T) {
        keep(
            &mut self.worst,
            &mut self.failures,
            |c| &c.1,
            v,
            || (i, *v, payload()),
        );
    }
    /// The candidates in case order, each once.
    pub fn in_order(self) -> Vec<(usize, Verdict, T)> {
        let mut all = self.failures;
        all.extend(self.worst);
        all.sort_by_key(|c| c.0);
        all.dedup_by_key(|c| c.0);
        all
    }
}

impl KernelStats {
    pub fn new(kernel: &str, signature: String, domain: &str, budget: f64) -> Self {
        KernelStats {
            kernel: kernel.into(),
            signature,
            domain: domain.into(),
            budget,
            ..Default::default()
        }
    }
    pub fn add(&mut self, rec: impl FnOnce() -> CaseRecord, v: &Verdict) {
        self.count(v);
        keep(&mut self.worst, &mut self.failures, |r| &r.verdict, v, rec);
    }
    /// The counts and the distributions of one case, without the cases kept for the report.
    pub fn count(&mut self, v: &Verdict) {
        self.cases += 1;
        self.in_domain += v.in_domain as u64;
        self.unjudged += !v.judged as u64;
        self.conformance += (v.judged && v.conformance) as u64;
        self.correctness += (v.judged && v.correctness) as u64;
        self.stability += (v.in_domain && v.stability) as u64;
        self.nonfinite += v.nonfinite as u64;
        self.indeterminate += v.indeterminate as u64;
        if v.judged {
            self.ulps.push(v.ulp as f32);
        }
        if v.in_domain {
            self.widths.push(v.width as f32);
        }
    }
    /// Statistics of no cases yet, for the same kernel: one part of a batch.
    pub fn empty_like(&self) -> Self {
        KernelStats::new(
            &self.kernel,
            self.signature.clone(),
            &self.domain,
            self.budget,
        )
    }
    /// The counts of cases that come after these (`count`'s part of `add`).
    pub fn merge_counts(&mut self, later: &KernelStats) {
        self.cases += later.cases;
        self.in_domain += later.in_domain;
        self.unjudged += later.unjudged;
        self.conformance += later.conformance;
        self.correctness += later.correctness;
        self.stability += later.stability;
        self.nonfinite += later.nonfinite;
        self.indeterminate += later.indeterminate;
        self.ulps.extend_from_slice(&later.ulps);
        self.widths.extend_from_slice(&later.widths);
    }
    /// Close the statistics (medians).
    pub fn finish(&mut self) {
        let med = |v: &mut Vec<f32>| -> f64 {
            if v.is_empty() {
                return 0.0;
            }
            let k = v.len() / 2;
            v.select_nth_unstable_by(k, |a, b| a.total_cmp(b));
            v[k] as f64
        };
        self.ulp_median = med(&mut self.ulps);
        self.width_median = med(&mut self.widths);
        self.ulp_max = self.ulps.iter().cloned().fold(0.0, f32::max) as f64;
        self.width_max = self.widths.iter().cloned().fold(0.0, f32::max) as f64;
        if self.ulps.iter().any(|u| u.is_infinite()) {
            self.ulp_max = f64::INFINITY;
        }
        if self.widths.iter().any(|u| u.is_infinite()) {
            self.width_max = f64::INFINITY;
        }
        self.ulps = vec![];
        self.widths = vec![];
    }
    /// Cases whose conformance and correctness were judged.
    pub fn judged(&self) -> u64 {
        self.cases - self.unjudged
    }
    pub fn pass(&self) -> bool {
        self.cases > 0
            && self.conformance == self.judged()
            && self.correctness == self.judged()
            && self.stability == self.in_domain
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Statistics folded a chunk at a time (counts, then each chunk's candidates in order) keep
    /// what one pass of `add` over every case keeps: the same counts, the same worst case and the
    /// same failures, ties in the ULP error and every severity among them.
    #[test]
    fn statistics_by_chunks_keep_what_one_pass_keeps() {
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let verdicts: Vec<Verdict> = (0..5000)
            .map(|_| {
                let r = next();
                Verdict {
                    in_domain: r & 1 == 0,
                    judged: r & 6 != 0,
                    conformance: r % 61 != 0,
                    correctness: r % 89 != 0,
                    stability: r % 47 != 0,
                    indeterminate: r % 53 == 0,
                    nonfinite: false,
                    // few distinct values, so that ties happen
                    ulp: ((r >> 20) % 17) as f64 * 0.5,
                    width: ((r >> 30) % 5) as f64 * 1e-4,
                }
            })
            .collect();
        let record = |i: usize, v: &Verdict| CaseRecord {
            args: vec![i as f32],
            gpu: vec![],
            envelope: vec![],
            math: vec![],
            reference: vec![],
            verdict: *v,
        };
        let mut one = KernelStats::new("k", String::new(), "", 1.0);
        for (i, v) in verdicts.iter().enumerate() {
            one.add(|| record(i, v), v);
        }
        for chunk in [1, 7, 64, 1000, 5000] {
            let mut whole = KernelStats::new("k", String::new(), "", 1.0);
            for (c, part) in verdicts.chunks(chunk).enumerate() {
                let (mut counts, mut candidates) = (whole.empty_like(), Candidates::default());
                for (k, v) in part.iter().enumerate() {
                    counts.count(v);
                    // the payload names its case: a payload that strays to another case's
                    // record changes the kept cases' args below
                    candidates.offer(c * chunk + k, v, || c * chunk + k);
                }
                whole.merge_counts(&counts);
                for (i, v, payload) in candidates.in_order() {
                    assert_eq!(payload, i, "case {i} carries another case's payload");
                    keep(
                        &mut whole.worst,
                        &mut whole.failures,
                        |r| &r.verdict,
                        &v,
                        || record(payload, &v),
                    );
                }
            }
            let key = |s: &KernelStats| {
                (
                    (s.cases, s.in_domain, s.unjudged, s.conformance),
                    (s.correctness, s.stability, s.indeterminate),
                    s.worst.as_ref().map(|w| w.args[0]),
                    s.failures.iter().map(|f| f.args[0]).collect::<Vec<_>>(),
                    (s.ulps.clone(), s.widths.clone()),
                )
            };
            assert!(
                one.failures.len() > KEEP_FAILURES,
                "the cases fail too rarely to test"
            );
            assert_eq!(key(&whole), key(&one), "chunks of {chunk}");
        }
    }
}
