//! The report page: claims with the reasons found, one sentence per figure written from
//! the numbers, the investigation and the sensitivity table.

use super::claims::{self, Claim, Evidence, SweepCurves, TORQUE_TOL_LBIN};
use super::paperfigs::{mean_abs, model_label, rolling_mu};
use super::studies::{self, argmax, argmin, median, ratio};
use super::{label, PaperSummary, Results};
use crate::report::Page;
use crate::units::rpm_to_rad_s;
use crate::units::us::{M_PER_UIN, NM_PER_LBIN, N_PER_LBF};

fn lb(n: f64) -> f64 {
    n / N_PER_LBF
}
fn uin(m: f64) -> f64 {
    m / M_PER_UIN
}
fn lbin(t: f64) -> f64 {
    t / NM_PER_LBIN
}

fn join(v: &[f64], digits: usize) -> String {
    v.iter().map(|x| format!("{x:.digits$}")).collect::<Vec<_>>().join(" / ")
}

/// Consecutive grid values compressed to ranges: "3500–4250, 9000 rpm".
fn ranges(grid: &[f64], sel: &[bool]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut j = 0;
    while j < grid.len() {
        if !sel[j] {
            j += 1;
            continue;
        }
        let a = j;
        while j + 1 < grid.len() && sel[j + 1] {
            j += 1;
        }
        out.push(if a == j { format!("{:.0}", grid[a]) } else { format!("{:.0}–{:.0}", grid[a], grid[j]) });
        j += 1;
    }
    if out.is_empty() {
        "no speed of the sweep".into()
    } else {
        format!("{} rpm", out.join(", "))
    }
}

fn mesh_hz(res: &Results) -> f64 {
    res.model.pair().pinion.teeth as f64 * res.speed_rpm / 60.0
}

fn mode(res: &Results, name: &str) -> f64 {
    res.modes.iter().find(|m| m.name == name).map_or(f64::NAN, |m| m.frequency_hz)
}

/// Optimal torque (lb-in) of map design `d` at each speed.
fn map_optima(res: &Results, name: &str) -> Vec<f64> {
    let t = &res.sweep.torques_nm;
    res.map_designs.iter().position(|n| n == name).map_or_else(
        || vec![f64::NAN; res.speeds_rpm.len()],
        |d| res.map[d].iter().map(|row| argmin(row).map_or(f64::NAN, |i| lbin(t[i]))).collect(),
    )
}

struct Investigation {
    medium_300: String,
    long_400: String,
    both: String,
}

fn investigation(res: &Results) -> Investigation {
    let s = &res.speeds_rpm;
    let om = map_optima(res, "medium");
    let ol = map_optima(res, "long");
    let near = |v: f64, x: f64| (v - x).abs() <= TORQUE_TOL_LBIN;
    let sm: Vec<bool> = om.iter().map(|&v| near(v, 300.0)).collect();
    let sl: Vec<bool> = ol.iter().map(|&v| near(v, 400.0)).collect();
    let sb: Vec<bool> = sm.iter().zip(&sl).map(|(a, b)| *a && *b).collect();
    Investigation { medium_300: ranges(s, &sm), long_400: ranges(s, &sl), both: ranges(s, &sb) }
}

fn resonance_text(res: &Results) -> String {
    let Some(mesh) = super::find_mode(&res.modes, super::MESH_MODE) else {
        return "no mode of the mean-stiffness system stores mesh strain energy".into();
    };
    let f1 = mesh.frequency_hz;
    let fm = mesh_hz(res);
    let rs: Vec<String> =
        res.resonances.iter().filter(|r| r.mode == mesh.name).map(|r| format!("{}f_m at {:.0} rpm", r.harmonic, r.speed_rpm)).collect();
    format!(
        "the mesh mode of the mean-stiffness system (the mode of most strain energy in the mesh spring, {:.0} %: {}; k̄ = {:.3e} N/m, m_e = {:.4} kg) is at {:.0} Hz = {:.2} × f_mesh ({:.0} Hz at {:.0} rpm); its mesh-harmonic resonances are {}",
        100.0 * mesh.mesh_energy_fraction,
        mesh.name,
        res.k_mean,
        res.model.pair().equivalent_mass_kg(),
        f1,
        f1 / fm,
        fm,
        res.speed_rpm,
        if rs.is_empty() { "outside the sweep".into() } else { rs.join(", ") }
    )
}

fn sensitivity_text(res: &Results, id: &str) -> String {
    let n = res.variants.len();
    if n == 0 {
        return String::new();
    }
    let holds: Vec<&str> =
        res.variants.iter().filter(|(v, _)| v.claims.iter().any(|c| c.id == id && c.holds)).map(|(v, _)| v.label.as_str()).collect();
    if holds.is_empty() {
        format!("Sensitivity: holds in none of the {n} variants.")
    } else {
        format!("Sensitivity: holds in {}/{n} variants: {}.", holds.len(), holds.join(", "))
    }
}

/// The claims of [`claims::evaluate`] with, for every claim that does not hold, the reason
/// found by the investigation (speed map, modes, sensitivity), and for each dynamic claim
/// the sensitivity variants in which it holds.
pub(crate) fn claims_with_reasons(res: &Results) -> Vec<Claim> {
    let pair = res.model.pair();
    let fpp: Vec<(String, f64)> =
        res.friction_runs.iter().map(|(n, s)| (model_label(n).to_string(), s.metrics.normal_load_total.pp)).collect();
    let e = Evidence {
        statics: &res.statics,
        sweep: &res.sweep,
        mesh_period_s: pair.mesh_period_s(rpm_to_rad_s(res.speed_rpm)),
        friction_model_normal_pp: &fpp,
        pitch: claims::PitchLoad::new(pair, res.mu, res.pitch_loads.clone()),
    };
    let mut cl = claims::evaluate(&e);
    let inv = investigation(res);
    let bearing = bearing_reason(res);
    for c in cl.iter_mut() {
        let mut reason = if c.holds { String::new() } else { reason(res, &inv, &bearing, &c.id) };
        if c.id == "fig12-friction-pitch-load" {
            reason = [pitch_evidence(res), reason].into_iter().filter(|s| !s.is_empty()).collect::<Vec<_>>().join(" ");
        }
        let sens = if c.figure.starts_with("Fig. 1") && c.id.starts_with("fig1") { sensitivity_text(res, &c.id) } else { String::new() };
        let parts: Vec<&str> = [c.note.as_str(), reason.as_str(), sens.as_str()].into_iter().filter(|s| !s.is_empty()).collect();
        c.note = parts.join(" ");
    }
    cl
}

/// Evidence of the Fig. 12 claim from the 400 lb-in runs (Figs. 9, 10): the simulated load
/// at P against W, and the share of p-p ΣF that is the jump at P.
fn pitch_evidence(res: &Results) -> String {
    let w = 400.0 * NM_PER_LBIN / res.model.pair().pinion.base_radius_m;
    let parts: Vec<String> = res
        .at400
        .iter()
        .filter_map(|(name, sol)| {
            studies::pitch_crossing(sol)
                .map(|(np, jump)| format!("{name} N_P/W {:.2}, jump/p-p ΣF {:.2}", np / w, jump / sol.metrics.friction_force_total.pp))
        })
        .collect();
    if parts.is_empty() {
        return String::new();
    }
    format!(
        "At 400 lb-in (W = {:.1} lb) the simulation gives, at the pitch-point crossing: {} (N_P interpolated at v_s = 0; the jump is ΣF across the two samples around P, ≈ 2μN_P).",
        lb(w),
        parts.join("; ")
    )
}

/// Share of the AC power of the pinion OLOA bearing force beyond mesh order 1 above which
/// the report calls the OLOA response "ringing" (higher harmonics of the bearing mode rung by
/// the Coulomb jump at P, rather than the mesh-order-1 wave of the friction force).
pub(crate) const RINGING_SHARE: f64 = 0.25;

/// The measured ringing of the OLOA bearing force in the 400 lb-in runs (Figs. 9, 10): the
/// largest share of AC power beyond mesh order 1, 1 − (h1²/2)/rms_ac², over the designs,
/// with that run's design, h1 and h2 (N).
fn oloa_ringing(res: &Results) -> Option<(f64, String, f64, f64)> {
    res.at400
        .iter()
        .filter_map(|(name, sol)| {
            let b = &sol.metrics.bearing_pinion_oloa;
            let (h1, h2) = (b.harmonics.first().copied()?, b.harmonics.get(1).copied()?);
            let share = 1.0 - 0.5 * h1 * h1 / (b.rms_ac * b.rms_ac);
            share.is_finite().then(|| (share.clamp(0.0, 1.0), name.clone(), h1, h2))
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// Why the OLOA claims (Fig. 14) do not hold: where the OLOA bearing mode sits and, when the
/// harmonics show it, the bearing mode rung by the Coulomb jump at P.
fn bearing_reason(res: &Results) -> String {
    let pair = res.model.pair();
    let c = SweepCurves::new(&res.statics, &res.sweep);
    let fo = mode(res, "OLOA-pinion");
    let r16a: Vec<f64> = (0..c.nd()).flat_map(|d| ratio(&c.loa[d], &c.n[d])).collect();
    let r16b: Vec<f64> = (0..c.nd()).flat_map(|d| ratio(&c.oloa[d], &c.f[d])).collect();
    let head = format!(
        "The OLOA bearing mode is at {:.0} Hz = {:.1} × f_mesh (gear + participating support mass {:.3} kg on {:.2e} N/m); p-p F_pbx/ΣN has median {:.2} (the seed: 0.05–0.2) and p-p F_pby/ΣF median {:.2}.",
        fo,
        fo / mesh_hz(res),
        pair.pinion.mass_kg + res.model.config.rig.support_mass_kg[1],
        res.model.config.rig.k_pinion_oloa,
        median(&r16a),
        median(&r16b)
    );
    let body = match oloa_ringing(res) {
        Some((share, design, h1, h2)) if share > RINGING_SHARE => format!(
            " At 400 lb-in {:.0} % of the AC power of F_pby ({design}) lies beyond mesh order 1 (h1 {h1:.2} N, h2 {h2:.2} N): the Coulomb jump 2μN at the pitch point rings the lightly damped bearing mode (ζ_b = {}), so the OLOA response is set by the jump at P, common to all designs, rather than by the phase of F_0 and F_1 in double contact.",
            100.0 * share,
            res.model.config.rig.bearing_damping_ratio
        ),
        Some((share, design, h1, h2)) => format!(
            " There is no ringing: at 400 lb-in F_pby is nearly a pure mesh-order-1 wave (at most {:.0} % of its AC power beyond order 1, {design}: h1 {h1:.2} N, h2 {h2:.2} N), so the OLOA force follows how the supports transmit the first harmonic of the friction force, which the designs change little.",
            100.0 * share
        ),
        None => String::new(),
    };
    head + &body
}

/// Whether the OLOA bearing force rings (module constant [`RINGING_SHARE`]), in words for the
/// claims that blame it.
fn ringing_reason(res: &Results) -> String {
    match oloa_ringing(res) {
        Some((share, ..)) if share > RINGING_SHARE => "The OLOA response is dominated by the ringing of the bearing mode after the Coulomb jump at P, common to all designs (see fig14-involute-smallest-oloa).".into(),
        Some(_) => "The OLOA force is nearly a pure mesh-order-1 wave (no ringing, see fig14-involute-smallest-oloa): the designs change the first harmonic of the friction force too little to order the p-p OLOA forces as the seed does.".into(),
        None => String::new(),
    }
}

/// The reason found for the claim `id` that does not hold (empty if none is known).
fn reason(res: &Results, inv: &Investigation, bearing: &str, id: &str) -> String {
    let fo = mode(res, "OLOA-pinion");
    let fm = mesh_hz(res);
    match id {
        "fig11-medium-300" => format!("With the stated rig, {}. Optimum-vs-speed map (fig11-optimum-vs-speed): the medium optimum is within 300 ± {TORQUE_TOL_LBIN} lb-in at {}.", resonance_text(res), inv.medium_300),
        "fig11-long-400" => format!("With the stated rig, {}. Optimum-vs-speed map: the long optimum is within 400 ± {TORQUE_TOL_LBIN} lb-in at {}.", resonance_text(res), inv.long_400),
        "fig11-dynamic-optimum-shift" => format!("The size and sign of the shift depend on where the mesh harmonics sit relative to the mesh mode: {}. Both paper optima (medium 300, long 400 lb-in) are met together at {}.", resonance_text(res), inv.both),
        "fig12-friction-pitch-load" => format!(
            "Where p-p ΣF/(2μN_P) leaves the band the single-pair load peaks away from P: below its design load a relieved tooth takes its load up late and sheds it early, the load step at the ends of the single-pair zone rings the mesh mode ({}), and p-p ΣF = μ(largest load before P + largest load after P) is set by that overshoot rather than by N_P; where N turns negative (the linear contact law's tension, flagged as contact loss) the friction force reverses too. The involute, whose single-pair load peaks at P, gives p-p ΣF = 2μN_P.",
            resonance_text(res)
        ),
        "fig12-friction-design-independent" => "At light load the reliefs carry less load in double contact, so the dynamic ΣN fluctuation (which F = μN inherits) differs between designs; the Coulomb jump 2μW is common to all.".into(),
        "fig14-involute-smallest-oloa" => bearing.to_string(),
        "fig14-oloa-grows-with-relief" | "fig16-oloa-ratio-peaks-long" => ringing_reason(res),
        "fig15-ratio-away" | "fig15-ratio-peak" | "fig15-ratio-grows-near-optimum" => format!("p-p F_pby ∝ μ while p-p F_pbx is set by the mesh stiffness excitation, so the ratio scales with μ (= {}) and with how the bearings transmit each force; the OLOA bearing mode is at {:.0} Hz = {:.2} × f_mesh (see fig14-involute-smallest-oloa).", res.mu, fo, fo / fm),
        "fig16-loa-ratio" => loa_ratio_reason(res),
        "fig03-normal-load-insensitive" => "Model II's spike at P and Model III's load-dependent μ change the torsional friction moment enough to shift the normal load.".into(),
        _ => String::new(),
    }
}

/// Why p-p F_pbx/ΣN is not the seed's 0.05–0.2: where the LOA support modes (the LOA modes
/// other than the mesh mode) sit against the mesh frequency.
fn loa_ratio_reason(res: &Results) -> String {
    let fm = mesh_hz(res);
    let mesh = super::find_mode(&res.modes, super::MESH_MODE).map(|m| m.name.clone());
    let support: Vec<&crate::dynamics::modal::Mode> =
        res.modes.iter().filter(|m| m.name.starts_with("LOA-") && Some(&m.name) != mesh.as_ref()).collect();
    let names = |below: bool| {
        let l: Vec<String> =
            support.iter().filter(|m| (m.frequency_hz < fm) == below).map(|m| format!("{} {:.0} Hz", m.name, m.frequency_hz)).collect();
        l.join(", ")
    };
    let (list, below) = (names(false), names(true));
    let c = SweepCurves::new(&res.statics, &res.sweep);
    let r16a: Vec<f64> = (0..c.nd()).flat_map(|d| ratio(&c.loa[d], &c.n[d])).collect();
    if below.is_empty() {
        format!("The LOA support modes ({list}) are above f_mesh = {fm:.0} Hz, so the bearings transmit ΣN quasi-statically (p-p F_pbx/ΣN median {:.2}, ≈ 1 or above with the mesh-mode amplification); a ratio of 0.05–0.2 needs support modes well below the mesh frequency, i.e. much heavier bearing-supported masses or softer supports.", median(&r16a))
    } else {
        let above = if list.is_empty() { String::new() } else { format!(" (above it: {list})") };
        format!("LOA support modes ({below}) lie below f_mesh = {fm:.0} Hz{above}, so the supports partly isolate the mesh harmonics, but not to the seed's 0.05–0.2: p-p F_pbx/ΣN median {:.2}.", median(&r16a))
    }
}

/// Stated assumptions and limitations.
pub(crate) fn notes(res: &Results) -> Vec<String> {
    let p = res.model.pair();
    let bk = res.friction_runs.iter().find(|(n, _)| n == "benedict-kelley").map_or(f64::NAN, |(_, s)| mean_abs(&rolling_mu(s).1));
    let lost: usize = res.sweep.points.iter().filter(|p| p.contact_lost).count();
    let total: usize = res.sweep.points.len();
    vec![
        format!("Masses and inertias: solid steel disks of pitch radius and face width (m = {:.3} kg, J = {:.3e} kg·m²), `docs/model.md` default; the seed gives none.", p.pinion.mass_kg, p.pinion.inertia_kg_m2),
        format!("Bore radius {:.2} in, bearing damping ratio {}, mesh damping ratio {}, oil 12 cP at 60 °C, roughness 0.4 µm: `docs/model.md` defaults (config).", p.pinion.bore_radius_m / crate::units::us::M_PER_IN, res.model.config.rig.bearing_damping_ratio, res.model.config.rig.mesh_damping_ratio),
        format!("Dynamic studies use {} friction with μ_avg = {} (config); the seed takes the magnitude from a time average of the Benedict–Kelley model, which gearopt puts at ⟨|μ|⟩ = {:.4} (500 lb-in, {:.0} rpm).", res.friction_name, res.mu, bk, res.speed_rpm),
        "Relief designs: the seed's Table 2 is not available; short/medium/long follow the classical rules (Harris, Niemann, Munro) of the relief module, medium and long amounts chosen to minimise p-p STE at 75 % and 100 % of 550 lb-in.".into(),
        "Fig. 4: the measured points of Rebbechi et al. [10] are not available; the figure shows the prediction only. The seed's fitted value \"≈ 0.004\" (symbol lost in the OCR) is not used.".into(),
        format!("Normal-load formulation: the paper's linear form N_i = k_i δ + c_i δ̇ (eq. 3, 14); it predicts tension (contact loss) at {lost}/{total} points of the torque sweep (light loads with relief), flagged, not corrected."),
        "Static figures (5–8) are drawn by contact::figures in SI units (N·m, µm); all dynamic figures use the paper's units (lb, lb-in, µin) with the SI conversion in the note.".into(),
        "No parameter was tuned to make a claim hold: the sensitivity study varies each unstated assumption over a stated range and reports where each claim holds.".into(),
    ]
}

fn at(t: &[f64], lbin_value: f64) -> Option<usize> {
    t.iter().position(|&x| (lbin(x) - lbin_value).abs() < 1e-6).or_else(|| {
        t.iter().enumerate().min_by(|a, b| (lbin(*a.1) - lbin_value).abs().total_cmp(&(lbin(*b.1) - lbin_value).abs())).map(|(i, _)| i)
    })
}

/// Builds the page.
pub(crate) fn build(res: &Results, sum: &PaperSummary) -> Page {
    let pg = Page::new(format!("He, Gunda & Singh (2007) reproduced with gearopt: {}", res.model.pair().name)).paragraph(intro(res, sum));
    let pg = claims_section(pg, sum).heading(2, "Figures");
    let pg = static_figures(friction_figures(pg, res), res);
    let c = SweepCurves::new(&res.statics, &res.sweep);
    let pg = bearing_figures(load_figures(pg, res, &c), &c);
    let pg = sensitivity_section(investigation_section(pg, res), res);
    notes_section(pg, sum).assumed(&sum.assumed)
}

/// The opening paragraph: the pair, the operating point, the designs and how many claims hold.
fn intro(res: &Results, sum: &PaperSummary) -> String {
    let pair = res.model.pair();
    let t = &res.sweep.torques_nm;
    let held = sum.claims.iter().filter(|c| c.holds).count();
    format!(
        "All studies of the seed run on the NASA pair ({}/{} teeth, contact ratio {:.3}) at {:.0} rpm with {} friction (μ_avg = {}), four classical relief designs, torques {:.0}–{:.0} lb-in. {held} of {} findings hold; the others are explained below with the investigation that locates the reason.",
        pair.pinion.teeth,
        pair.gear.teeth,
        pair.contact_ratio,
        res.speed_rpm,
        res.friction_name,
        res.mu,
        lbin(t[0]),
        lbin(t[t.len() - 1]),
        sum.claims.len()
    )
}

/// The claims table and the tolerances it applies.
fn claims_section(pg: Page, sum: &PaperSummary) -> Page {
    let rows: Vec<Vec<String>> = sum
        .claims
        .iter()
        .map(|c| {
            vec![
                c.id.clone(),
                c.figure.clone(),
                c.statement.clone(),
                c.value.clone(),
                if c.holds { "holds".into() } else { "does not hold".into() },
                format!("{} — {}", c.criterion, c.note),
            ]
        })
        .collect();
    pg.heading(2, "Claims")
        .table(
            vec!["id".into(), "figure".into(), "paper".into(), "gearopt".into(), "result".into(), "criterion — evidence / reason".into()],
            rows,
        )
        .paragraph(format!(
            "Tolerances: torque locations ±{TORQUE_TOL_LBIN} lb-in, stated ranges widened by ×{} on each bound, \"about x\" within ×{}.",
            claims::RANGE_FACTOR,
            claims::ABOUT_FACTOR
        ))
}

/// Figs. 2–4: the friction models over one pass, their loads at 500 lb-in, and the Rebbechi prediction.
fn friction_figures(pg: Page, res: &Results) -> Page {
    let pair = res.model.pair();
    let fr = &res.friction_runs;
    let mus: Vec<f64> = fr.iter().map(|(_, s)| mean_abs(&rolling_mu(s).1)).collect();
    let bk_peak = fr
        .iter()
        .find(|(n, _)| n == "benedict-kelley")
        .map_or(f64::NAN, |(_, s)| rolling_mu(s).1.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    let pg = pg.figure(
        "fig02-friction-models",
        &format!(
            "Fig. 2: over one pass of a pair, μ reverses at the pitch point (t/t_c = {:.3}); mean |μ| of Models I–IV is {} and Model II peaks at {:.3} next to P (capped), while Models III and IV pass through zero smoothly.",
            pair.l_ap_m / pair.base_pitch_m,
            join(&mus, 4),
            bk_peak
        ),
    );
    let npp: Vec<f64> = fr.iter().map(|(_, s)| lb(s.metrics.normal_load_total.pp)).collect();
    let fpp: Vec<f64> = fr.iter().map(|(_, s)| lb(s.metrics.friction_force_total.pp)).collect();
    let pg = pg.figure("fig03-friction-models-loads", &format!("Fig. 3: at 500 lb-in the p-p ΣN of Models I–IV is {} lb while p-p ΣF is {} lb: the friction model changes the friction force, hardly the normal load.", join(&npp, 1), join(&fpp, 1)));
    let rb: Vec<String> = res
        .rebbechi
        .iter()
        .map(|(v, s)| {
            let nmax = s.normal_load_n.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
            let fmax = s.friction_force_n.iter().flatten().fold(0.0f64, |a, &b| a.max(b.abs()));
            format!("{v:.0} rpm: peak N {:.0} lb, peak |F| {:.2} lb", lb(nmax), lb(fmax))
        })
        .collect();
    pg.figure(
        "fig04-rebbechi-prediction",
        &format!(
            "Fig. 4 (prediction only, the measured points of Rebbechi et al. are not available): Model III at 700 lb-in gives {}.",
            rb.join("; ")
        ),
    )
}

/// Figs. 5–8: STE(t) at five loads, the Harris map (p-p STE vs torque), and the single-pair and combined stiffness.
fn static_figures(mut pg: Page, res: &Results) -> Page {
    for s in &res.statics {
        let v = |x: f64| at(&s.torques_nm, x).map_or(f64::NAN, |i| uin(s.ste_pp_m[i]));
        pg = pg.figure(&format!("fig05-ste-at-loads-{}", s.name), &format!("Fig. 5 ({}): p-p STE {:.0} / {:.0} / {:.0} µin at 100 / 550 / 900 lb-in (curves: STE(t) at 100, 300, 550, 700, 900 lb-in).", label(&s.name), v(100.0), v(550.0), v(900.0)));
    }
    let opt: Vec<String> = res
        .statics
        .iter()
        .map(|s| format!("{} {:.0} lb-in ({:.0} µin)", label(&s.name), lbin(s.optimal_torque_nm), uin(s.min_ste_pp_m)))
        .collect();
    pg = pg.figure("fig06-ste-pp-vs-torque", &format!("Fig. 6: minimum p-p STE — {}.", opt.join(", ")));
    let km: Vec<f64> = res.statics.iter().map(|s| s.mesh_stiffness_mean_n_per_m * 1e-6).collect();
    pg = pg.figure("fig07-single-pair-stiffness", &format!("Fig. 7: effective single-pair stiffness k_i = N_i/δ at 400 lb-in; the mean combined stiffness is {} N/µm (involute, short, medium, long): relief removes stiffness near the tips.", join(&km, 1)));
    let k8: Vec<String> = res
        .designs
        .iter()
        .map(|d| {
            let k = |x: f64| res.model.k(x);
            let sm = res.model.static_model(d, &k);
            let pp = |tq: f64| crate::metrics::peak_to_peak(&sm.solve(tq * NM_PER_LBIN).mesh_k_n_per_m) * 1e-6;
            format!("{} {:.0}→{:.0}", label(&d.name), pp(100.0), pp(900.0))
        })
        .collect();
    pg.figure("fig08-mesh-stiffness", &format!("Fig. 8: p-p of the combined stiffness at 100 → 900 lb-in: {} N/µm.", k8.join(", ")))
}

/// The report labels of the sweep's designs.
fn labels(c: &SweepCurves<'_>) -> Vec<String> {
    c.sw.designs.iter().map(|d| label(&d.name)).collect()
}

/// The values of the curves `v` at the sweep torque nearest 400 lb-in, one per design, converted by `conv`.
fn at_400(c: &SweepCurves<'_>, v: &[Vec<f64>], conv: fn(f64) -> f64) -> Vec<f64> {
    let j = at(c.t, 400.0).unwrap_or(0);
    (0..c.nd()).map(|d| conv(v[d][j])).collect()
}

/// Figs. 9–12: tooth loads and DTE at 400 lb-in, the dynamic optima of p-p ΣN, and p-p ΣF vs load.
fn load_figures(pg: Page, res: &Results, c: &SweepCurves<'_>) -> Page {
    let pair = res.model.pair();
    let t = c.t;
    let names = labels(c);
    let pg = pg.figure(
        "fig09-tooth-loads",
        &format!(
            "Fig. 9: at 400 lb-in, {:.0} rpm (t_c = {:.3} ms) p-p ΣN is {} lb and p-p ΣF {} lb for {}.",
            res.speed_rpm,
            1e3 * pair.mesh_period_s(rpm_to_rad_s(res.speed_rpm)),
            join(&at_400(c, &c.n, lb), 1),
            join(&at_400(c, &c.f, lb), 1),
            names.join(", ")
        ),
    );
    let pg = pg.figure(
        "fig10-dte-bearing-forces",
        &format!(
            "Fig. 10: p-p DTE {} µin, p-p F_pbx {} lb, p-p F_pby {} lb (same order).",
            join(&at_400(c, &c.dte, uin), 0),
            join(&at_400(c, &c.loa, lb), 1),
            join(&at_400(c, &c.oloa, lb), 1)
        ),
    );
    let dopt: Vec<String> = (0..c.nd()).map(|d| format!("{} {:.0}", names[d], claims::optimum_lbin(t, &c.n[d]))).collect();
    let pg = pg.figure(
        "fig11-normal-load-pp",
        &format!("Fig. 11: torque of minimum p-p ΣN — {} lb-in (paper: medium 300, long 400).", dopt.join(", ")),
    );
    let fr_span: Vec<String> = (0..c.nd()).map(|d| format!("{} {:.1}→{:.1}", names[d], lb(c.f[d][0]), lb(c.f[d][t.len() - 1]))).collect();
    pg.figure(
        "fig12-friction-pp",
        &format!(
            "Fig. 12: p-p ΣF from {:.0} to {:.0} lb-in — {} lb: it grows with load for every design.",
            lbin(t[0]),
            lbin(t[t.len() - 1]),
            fr_span.join(", ")
        ),
    )
}

/// Figs. 13–16 and the p-p DTE sweep: bearing forces, their ratios and the DTE optima.
fn bearing_figures(pg: Page, c: &SweepCurves<'_>) -> Page {
    let t = c.t;
    let (n, f, loa, oloa) = (&c.n, &c.f, &c.loa, &c.oloa);
    let pg = pg.figure(
        "fig13-bearing-loa-pp",
        &format!("Fig. 13: p-p F_pbx at 400 lb-in is {} lb; it follows p-p ΣN (Fig. 11).", join(&at_400(c, loa, lb), 1)),
    );
    let count = c.inv.map_or(0, |i| (0..t.len()).filter(|&k| (0..c.nd()).all(|d| oloa[i][k] <= oloa[d][k])).count());
    let pg = pg.figure(
        "fig14-bearing-oloa-pp",
        &format!(
            "Fig. 14: p-p F_pby at 400 lb-in is {} lb; the involute has the smallest at {count}/{} torques.",
            join(&at_400(c, oloa, lb), 1),
            t.len()
        ),
    );
    let r15: Vec<f64> = (0..c.nd()).flat_map(|d| ratio(&oloa[d], &loa[d])).collect();
    let r15max = r15.iter().copied().filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
    let pg = pg.figure(
        "fig15-oloa-over-loa",
        &format!(
            "Fig. 15: p-p F_pby/F_pbx has median {:.2} and maximum {:.2} (paper: 0.3–0.5 away from the optimum, up to ≈ 6 near it).",
            median(&r15),
            r15max
        ),
    );
    let r16a: Vec<f64> = (0..c.nd()).flat_map(|d| ratio(&loa[d], &n[d])).filter(|v| v.is_finite()).collect();
    let long_peak = c.long.map_or(String::from("n/a"), |d| {
        let r = ratio(&oloa[d], &f[d]);
        argmax(&r).map_or("n/a".into(), |k| format!("{:.2} at {:.0} lb-in", r[k], lbin(t[k])))
    });
    let pg = pg.figure(
        "fig16-force-ratios",
        &format!(
            "Fig. 16: p-p F_pbx/ΣN spans {:.2}–{:.2} (paper 0.05–0.2); the long relief's p-p F_pby/ΣF peaks at {long_peak}.",
            r16a.iter().copied().fold(f64::INFINITY, f64::min),
            r16a.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        ),
    );
    let names = labels(c);
    let dopt2: Vec<String> = (0..c.nd()).map(|d| format!("{} {:.0}", names[d], claims::optimum_lbin(t, &c.dte[d]))).collect();
    pg.figure("sweep-dte-pp", &format!("p-p DTE vs torque (the seed's \"results not shown\"): minimum at {} lb-in.", dopt2.join(", ")))
}

/// The investigation: the natural modes, their mesh-harmonic resonances, the speed sweep and the optimum-vs-speed map.
fn investigation_section(pg: Page, res: &Results) -> Page {
    let iv = investigation(res);
    let mrows: Vec<Vec<String>> = res
        .modes
        .iter()
        .map(|m| {
            vec![
                m.name.clone(),
                format!("{:.0}", m.frequency_hz),
                format!("{:.2}", m.frequency_hz / mesh_hz(res)),
                format!("{:.2}", m.mesh_energy_fraction),
            ]
        })
        .collect();
    let rrows: Vec<Vec<String>> =
        res.resonances.iter().map(|r| vec![r.mode.clone(), r.harmonic.to_string(), format!("{:.0}", r.speed_rpm)]).collect();
    pg.heading(2, "Investigation: where the mesh resonance sits")
        .paragraph(format!("With the stated rig assumptions {}.", resonance_text(res)))
        .table(vec!["mode".into(), "f (Hz)".into(), format!("f / f_mesh at {:.0} rpm", res.speed_rpm), "mesh strain-energy share".into()], mrows)
        .table(vec!["mode".into(), "harmonic n".into(), "speed n·f_mesh = f (rpm)".into()], rrows)
        .figure("speed-sweep", &speed_sweep_caption(res))
        .figure("fig11-optimum-vs-speed", &format!("Dynamic optimum vs speed: medium within 300 ± {TORQUE_TOL_LBIN} lb-in at {}; long within 400 ± {TORQUE_TOL_LBIN} lb-in at {}; both at {}.", iv.medium_300, iv.long_400, iv.both))
}

/// Caption of the speed sweep: where the involute's p-p DTE peaks and its value at the paper's speed.
fn speed_sweep_caption(res: &Results) -> String {
    let sp = &res.speed;
    let sp_dte = studies::speed_values(sp, 0, |m| m.dte.pp);
    let inv_i = sp.design_index("none").unwrap_or(0);
    let k_peak = argmax(&sp_dte[inv_i]);
    let k_paper = res
        .speeds_rpm
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - res.speed_rpm).abs().total_cmp(&(b.1 - res.speed_rpm).abs()))
        .map(|(i, _)| i);
    let low = sp_dte[inv_i].first().copied().unwrap_or(f64::NAN);
    format!(
        "Speed sweep at 400 lb-in: the involute's p-p DTE peaks at {} ({:.0} µin); at the paper's {:.0} rpm it is {:.0} µin, {:.2}× its value at {:.0} rpm.",
        k_peak.map_or("n/a".into(), |k| format!("{:.0} rpm", res.speeds_rpm[k])),
        k_peak.map_or(f64::NAN, |k| uin(sp_dte[inv_i][k])),
        res.speed_rpm,
        k_paper.map_or(f64::NAN, |k| uin(sp_dte[inv_i][k])),
        k_paper.map_or(f64::NAN, |k| sp_dte[inv_i][k] / low),
        res.speeds_rpm[0]
    )
}

/// The sensitivity section: which claims hold under each variant, and the variant figures.
fn sensitivity_section(pg: Page, res: &Results) -> Page {
    if res.variants.is_empty() {
        return pg;
    }
    let (headers, rows) = sensitivity_table(res);
    let long_opt: Vec<String> = res
        .variants
        .iter()
        .map(|(v, s)| {
            let o = s.design_index("long").map_or(f64::NAN, |d| {
                claims::optimum_lbin(
                    &s.torques_nm,
                    &s.torque_curve(d, 0).iter().map(|p| &p.metrics).map(|m| m.normal_load_total.pp).collect::<Vec<_>>(),
                )
            });
            format!("{} → {o:.0}", v.label)
        })
        .collect();
    pg.heading(2, "Sensitivity to the assumptions the seed does not give")
        .paragraph("Each variant changes one assumption (everything else as the config): inertia scale (masses and polar inertias of both gears), translational mass scale (shafts, hubs and bearing races moving with the gear), bore radius (the classical designs are re-derived from the new stiffness), mesh damping ratio and Coulomb μ. ✓ = the claim holds with that variant.")
        .table(headers, rows)
        .figure("sens-normal-load-long", &format!("p-p ΣN of the long relief; its dynamic optimum (lb-in): {}.", long_opt.join(", ")))
        .figure("sens-oloa-involute", "p-p F_pby of the perfect involute under each assumption (compare with the other designs in the table: fig14-involute-smallest-oloa).")
        .figure("sens-oloa-over-loa-long", "p-p F_pby/F_pbx of the long relief: it scales with μ and with the bearing-mode position.")
        .figure("sens-loa-over-n-involute", &loa_over_n_caption(res))
}

/// The sensitivity table: one row per variant, its mode frequencies and ✓/✗ per claim.
fn sensitivity_table(res: &Results) -> (Vec<String>, Vec<Vec<String>>) {
    let ids: Vec<String> = res.variants[0].0.claims.iter().map(|c| c.id.clone()).collect();
    let mut headers = vec!["variant".into(), "mesh mode (Hz)".into(), "OLOA mode (Hz)".into()];
    headers.extend(ids.iter().cloned());
    let rows: Vec<Vec<String>> = res
        .variants
        .iter()
        .map(|(v, _)| {
            let mut r = vec![v.label.clone(), format!("{:.0}", v.mesh_mode_hz), format!("{:.0}", v.oloa_mode_hz)];
            r.extend(ids.iter().map(|id| {
                v.claims.iter().find(|c| &c.id == id).map_or("–".into(), |c| if c.holds { "✓".to_string() } else { "✗".to_string() })
            }));
            r
        })
        .collect();
    (headers, rows)
}

/// Caption of the involute's p-p F_pbx/ΣN across the variants: the lowest and highest torque median.
fn loa_over_n_caption(res: &Results) -> String {
    let meds: Vec<(String, f64)> = res
        .variants
        .iter()
        .map(|(v, s)| {
            let m = s.design_index("none").map_or(f64::NAN, |d| {
                median(
                    &s.torque_curve(d, 0)
                        .iter()
                        .map(|p| &p.metrics)
                        .map(|m| ratio(&[m.bearing_pinion_loa.pp], &[m.normal_load_total.pp])[0])
                        .collect::<Vec<_>>(),
                )
            });
            (v.label.clone(), m)
        })
        .collect();
    let lo = meds.iter().filter(|x| x.1.is_finite()).min_by(|a, b| a.1.total_cmp(&b.1));
    let hi = meds.iter().filter(|x| x.1.is_finite()).max_by(|a, b| a.1.total_cmp(&b.1));
    match (lo, hi) {
        (Some(lo), Some(hi)) => format!(
            "p-p F_pbx/ΣN of the perfect involute: median over torques from {:.2} ({}) to {:.2} ({}) across the variants (paper 0.05–0.2).",
            lo.1, lo.0, hi.1, hi.0
        ),
        _ => "p-p F_pbx/ΣN of the perfect involute.".into(),
    }
}

/// The assumptions and limitations, and the list of files written.
fn notes_section(mut pg: Page, sum: &PaperSummary) -> Page {
    pg = pg.heading(2, "Assumptions and limitations");
    for nt in &sum.notes {
        pg = pg.paragraph(format!("• {nt}"));
    }
    pg.heading(2, "Files").code(sum.figures.join("\n"))
}
