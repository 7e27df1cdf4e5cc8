//! The stage coefficients of a steady state's RK4 steps (t0, midpoint, end of every step,
//! [`Coefs::stage_into`]), evaluated once per solve into a table that is reused from solve
//! to solve on the same thread.

use super::system::{Coefs, Stage, Step};

/// Stage coefficients of every step (t0, midpoint, end), evaluated once per solve.
/// The end stage of a step is reused as the start of the next one when both steps have
/// the same contact flags, pitch sides and regions (no jump at the boundary).
pub(crate) fn stages(co: &Coefs, steps: &[Step]) -> Vec<[Stage; 3]> {
    // filled in place (a stage is ~0.4 kB; copying each one was a tenth of a steady
    // state), in a table reused from an earlier solve on this thread
    let mut out = stage_table(steps.len());
    for (j, s) in steps.iter().enumerate() {
        let (done, rest) = out.split_at_mut(j);
        let row = &mut rest[0];
        match (j.checked_sub(1).map(|i| &steps[i]), done.last()) {
            (Some(ps), Some(prev)) if ps.contact == s.contact && ps.side == s.side && ps.region == s.region => row[0] = prev[2],
            _ => co.stage_into(s, s.t0, &mut row[0]),
        }
        co.stage_into(s, s.t0 + 0.5 * s.h, &mut row[1]);
        co.stage_into(s, s.t0 + s.h, &mut row[2]);
    }
    out
}

thread_local! {
    /// Stage tables of finished solves on this thread ([`super::solver::LinearPeriod::recycle`] hands
    /// one back), reused by the next solve: a table is ~1.2 kB per step and
    /// allocating and initialising one per steady state was ~5 % of an optimize run.
    static STAGE_TABLES: std::cell::RefCell<Vec<Vec<[Stage; 3]>>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// A stage table of `n` rows (contents unspecified: [`stages`] overwrites every field).
fn stage_table(n: usize) -> Vec<[Stage; 3]> {
    let mut v = STAGE_TABLES.with(|p| p.borrow_mut().pop()).unwrap_or_default();
    v.truncate(n);
    v.resize(n, [Stage::default(); 3]);
    v
}

/// Most rows of a table kept for reuse: 16 384 steps (≈ 20 MB), far above an optimize or
/// diagnose solve (≈ 260–2 000 steps); a larger table (a fine `steps_per_cycle`, up to 2²⁰)
/// is freed, so one such solve does not hold its memory for the rest of the process.
const MAX_KEPT_ROWS: usize = 1 << 14;

/// Hands a stage table back for reuse on this thread (a few, of at most [`MAX_KEPT_ROWS`]).
pub(crate) fn recycle_stage_table(v: Vec<[Stage; 3]>) {
    STAGE_TABLES.with(|p| {
        let mut p = p.borrow_mut();
        if p.len() < 4 && v.capacity() > 0 && v.capacity() <= MAX_KEPT_ROWS {
            p.push(v);
        }
    });
}

/// The stages of `st` with the damping of `co`'s formulation (c_i = ρ_c k_c for separation).
pub(crate) fn with_formulation(co: &Coefs, st: &[[Stage; 3]]) -> Vec<[Stage; 3]> {
    let rho = co.p.rho_c;
    let sep = co.formulation == super::Formulation::Separation;
    st.iter()
        .map(|s3| {
            s3.map(|mut s| {
                for c in s.pair.iter_mut() {
                    c.c = rho * if sep { c.k_c } else { c.k_eff };
                }
                s
            })
        })
        .collect()
}
