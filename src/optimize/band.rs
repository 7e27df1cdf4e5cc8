//! The support band (issue 24 item 4; `gearopt friction-sensitivity --support-band FILE`):
//! the friction sensitivity of the optimum ([`run_sensitivity`]) repeated over configs that
//! differ only in their shafts, bearings and housing.
//!
//! Why: the quantity the optimizer minimises is the bearing force, and on the NASA rig every
//! support value is an engineering estimate (docs/rig-supports.md). Within the plausible
//! range the support modes cross the mesh frequency, so one optimum says little without the
//! spread over that range. The study answers two questions per variant v:
//! - how far friction moves the recommended design (the shop-holdable point of the 1 %
//!   region): Δx_v = x_v(μ_last) − x_v(μ_first), in µm of amount and mm of roll length, and
//!   whether the 1 % regions of the two μ overlap (a move within the objective's flatness);
//! - what the relief is worth: G_v(μ) = 1 − (F̄_LOA + F̄_OLOA)(x) / (F̄_LOA + F̄_OLOA)(involute),
//!   the duty-cycle mean p-p pinion bearing forces of the objective (N).
//!
//! Then it states how much of the first variant's (the reference's) shift survives: the
//! range of Δx_v over the band.
//!
//! Band file (TOML; config paths are relative to the band file):
//! ```toml
//! name = "nasa-28t-rig support band"
//! description = "…"
//! [[variant]]
//! name = "central"                        # the first variant is the reference
//! config = "../nasa-28t-rig.toml"
//! what = "6 in span, 1 in journals, 6205 ball bearings, rigid housing"
//! ```

use super::sensitivity::{f1, num};
use super::{run_sensitivity, OptimizeError, Sensitivity, SensitivityJob, SensitivityRow};
use crate::dynamics::friction::FrictionKind;
use crate::error::Error;
use crate::report::{save_figure_default, write_atomic, Figure, Grid, LinePlot, Page, ReportError, Series, StagedDir};
use crate::study::Progress;
use crate::units::DisplayUnits;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Most variants of one band.
pub const MAX_VARIANTS: usize = 32;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBand {
    name: String,
    description: Option<String>,
    variant: Vec<RawVariant>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariant {
    name: String,
    config: String,
    what: String,
}

/// One support variant: a full gear-pair config and a line saying how its supports differ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Variant {
    /// Short name (unique in the band).
    pub name: String,
    /// Its config file (resolved against the band file's folder).
    pub config: PathBuf,
    /// What this variant's supports are.
    pub what: String,
}

/// A parsed band file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandFile {
    /// Band name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Variants; the first is the reference.
    pub variants: Vec<Variant>,
}

impl BandFile {
    /// Read and check a band file: 1…[`MAX_VARIANTS`] variants, unique names, every config
    /// an existing file. Errors name the file and `variant[i].field`.
    pub fn load(path: &Path) -> Result<BandFile, Error> {
        let err = |field: String, message: String| Error::Config { file: path.to_path_buf(), field, message };
        crate::report::register_input(path);
        crate::config::regular_file(path)?;
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io { path: path.to_path_buf(), source: e })?;
        let raw: RawBand = crate::config::Ctx { file: path }.parse_toml(&text)?;
        if raw.variant.is_empty() || raw.variant.len() > MAX_VARIANTS {
            return Err(err("variant".into(), format!("give 1…{MAX_VARIANTS} [[variant]] tables, got {}", raw.variant.len())));
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut variants: Vec<Variant> = Vec::with_capacity(raw.variant.len());
        for (i, v) in raw.variant.into_iter().enumerate() {
            if v.name.trim().is_empty() || variants.iter().any(|w| w.name == v.name) {
                return Err(err(format!("variant[{i}].name"), format!("must be a non-empty name used once, got {:?}", v.name)));
            }
            let config = dir.join(&v.config);
            if !config.is_file() {
                return Err(err(
                    format!("variant[{i}].config"),
                    format!("no config file {} (relative to the band file)", config.display()),
                ));
            }
            variants.push(Variant { name: v.name, config, what: v.what });
        }
        Ok(BandFile { name: raw.name, description: raw.description.unwrap_or_default(), variants })
    }
}

/// A band job: the band file, the objective, the μ list and where the report goes.
#[derive(Debug, Clone)]
pub struct BandJob {
    /// Band file.
    pub band: PathBuf,
    /// Objective file.
    pub objective: PathBuf,
    /// μ_avg values, in report order (at least two: the shift is last − first).
    pub mu: Vec<f64>,
    /// Friction law whose μ_avg is varied (as [`SensitivityJob::friction`]).
    pub friction: Option<FrictionKind>,
    /// Report folder; none = no report.
    pub out: Option<PathBuf>,
    /// Replace an existing report folder.
    pub force: bool,
}

/// The friction sensitivity of one variant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariantResult {
    /// The variant.
    pub variant: Variant,
    /// Its friction-sensitivity study.
    pub sensitivity: Sensitivity,
}

/// Results object of `friction-sensitivity --support-band`: `band.json` and `--json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Band {
    /// Band name.
    pub name: String,
    /// Band description.
    pub description: String,
    /// Band file.
    pub band_file: PathBuf,
    /// Objective name.
    pub objective_name: String,
    /// μ_avg values of every variant's study.
    pub mu: Vec<f64>,
    /// One result per variant, in the band file's order.
    pub variants: Vec<VariantResult>,
}

impl Band {
    /// The assumed values of the variants' configs ([`crate::config::Config::assumed`]):
    /// the common list when every variant has the same, else each item tagged with its variant.
    pub fn assumed(&self) -> Vec<String> {
        let first = self.variants.first().map(|v| v.sensitivity.assumed.clone()).unwrap_or_default();
        if self.variants.iter().all(|v| v.sensitivity.assumed == first) {
            return first;
        }
        let tagged =
            |v: &VariantResult| v.sensitivity.assumed.iter().map(|a| format!("{a} [variant {}]", v.variant.name)).collect::<Vec<_>>();
        self.variants.iter().flat_map(tagged).collect()
    }
}

/// Run the friction sensitivity of every variant (each with the job's objective and μ list).
/// The report folder is staged before the first variant and committed after the last.
pub fn run_band(job: &BandJob, progress: &dyn Progress) -> Result<Band, OptimizeError> {
    super::validate_mu_list(&job.mu)?;
    if job.mu.len() < 2 {
        return Err(OptimizeError::Argument {
            flag: "--mu",
            message: "a support band needs at least two μ values (the shift is last − first)".into(),
        });
    }
    let band = BandFile::load(&job.band)?;
    let objective = crate::objective::ObjectiveSpec::load(&job.objective)?;
    let staged = job.out.as_deref().map(|o| StagedDir::create(o, job.force)).transpose()?;
    let mut variants = Vec::with_capacity(band.variants.len());
    for v in &band.variants {
        let sj = SensitivityJob {
            config: v.config.clone(),
            stiffness_table: None,
            objective: job.objective.clone(),
            mu: job.mu.clone(),
            friction: job.friction,
            out: None,
            force: false,
        };
        variants.push(VariantResult { variant: v.clone(), sensitivity: run_sensitivity(&sj, progress)? });
    }
    let result = Band {
        name: band.name,
        description: band.description,
        band_file: job.band.clone(),
        objective_name: objective.name,
        mu: job.mu.clone(),
        variants,
    };
    if let Some(st) = staged {
        result.write(st.path())?;
        st.commit()?;
    }
    Ok(result)
}

/// The shift of one variant's recommended design (the shop-holdable point of the 1 %
/// region, [`SensitivityRow::recommended_amount_m`]) from the first μ to the last.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shift {
    /// Recommended amount at the first and the last μ (m).
    pub amount_m: (f64, f64),
    /// Recommended roll length at the first and the last μ (m).
    pub length_m: (f64, f64),
    /// What the relief is worth at the first and the last μ (%, [`SensitivityRow::relief_worth_percent`]).
    pub worth_percent: (f64, f64),
    /// The 1 % regions of the first and the last μ overlap in amount and in length: friction
    /// moves the optimum less than the objective's own flatness.
    pub regions_overlap: bool,
    /// Both end rows are usable optima (feasible and converged).
    pub ok: bool,
}

fn overlap((a0, a1): (f64, f64), (b0, b1): (f64, f64)) -> bool {
    a0 <= b1 && b0 <= a1
}

impl VariantResult {
    /// The shift from the first μ to the last (None with fewer than two rows).
    pub fn shift(&self) -> Option<Shift> {
        let rows = &self.sensitivity.rows;
        let (a, b) = (rows.first()?, rows.last()?);
        if rows.len() < 2 {
            return None;
        }
        Some(Shift {
            amount_m: (a.recommended_amount_m, b.recommended_amount_m),
            length_m: (a.recommended_length_m, b.recommended_length_m),
            worth_percent: (a.relief_worth_percent, b.relief_worth_percent),
            regions_overlap: overlap(a.region_1pct_amount_m, b.region_1pct_amount_m)
                && overlap(a.region_1pct_length_m, b.region_1pct_length_m),
            ok: a.ok() && b.ok(),
        })
    }
}

/// The involute's duty-mean p-p LOA + OLOA pinion bearing force of a row (N).
fn involute_total(r: &SensitivityRow) -> f64 {
    r.involute_bearing_loa_pp_mean_n + r.involute_bearing_oloa_pp_mean_n
}

/// "lo–hi" of a region scaled by `k`, with `d` decimals ("–" if not finite).
fn range((lo, hi): (f64, f64), k: f64, d: usize) -> String {
    if lo.is_finite() && hi.is_finite() {
        format!("{:.d$}–{:.d$}", lo * k, hi * k)
    } else {
        "–".into()
    }
}

/// A range of amounts (`amount`) or lengths as a table cell in the config's units.
fn span(r: (f64, f64), u: DisplayUnits, amount: bool) -> String {
    if amount {
        range(r, u.length(1.0), u.small_decimals(1))
    } else {
        range(r, u.big(1.0), u.big_decimals(2))
    }
}

/// A table cell `amount / length` in the config's units (µm / mm or µin / in).
fn relief_cell(amount_m: f64, length_m: f64, u: DisplayUnits) -> String {
    format!("{} / {}", u.small_cell(amount_m, 1), u.mm_cell(length_m, 2))
}

impl Band {
    /// `band.csv`: one row per variant and μ.
    pub fn to_csv(&self) -> Result<Vec<u8>, csv::Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
            "variant",
            "mu",
            "relief_amount_m",
            "relief_length_m",
            "region_1pct_amount_min_m",
            "region_1pct_amount_max_m",
            "region_1pct_length_min_m",
            "region_1pct_length_max_m",
            "recommended_amount_m",
            "recommended_length_m",
            "objective",
            "recommended_bearing_total_pp_mean_N",
            "involute_bearing_total_pp_mean_N",
            "relief_worth_percent",
            "at_bound",
            "status",
        ])?;
        for v in &self.variants {
            for r in &v.sensitivity.rows {
                let nums = [
                    r.mu,
                    r.relief_amount_m,
                    r.relief_length_m,
                    r.region_1pct_amount_m.0,
                    r.region_1pct_amount_m.1,
                    r.region_1pct_length_m.0,
                    r.region_1pct_length_m.1,
                    r.recommended_amount_m,
                    r.recommended_length_m,
                    r.objective,
                    r.recommended_bearing_total_pp_mean_n,
                    involute_total(r),
                    r.relief_worth_percent,
                ];
                let mut rec = vec![v.variant.name.clone()];
                rec.extend(nums.into_iter().map(num));
                rec.extend([r.at_bound.clone(), r.status.clone()]);
                w.write_record(&rec)?;
            }
        }
        w.into_inner().map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))
    }

    /// `band.json` (pretty, non-finite numbers as `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The range (min, max) over the usable variants of `f` of the shift; None if none is usable.
    fn shift_range(&self, f: impl Fn(&Shift) -> f64) -> Option<(f64, f64)> {
        let v: Vec<f64> = self.variants.iter().filter_map(|v| v.shift()).filter(|s| s.ok).map(|s| f(&s)).collect();
        (!v.is_empty()).then(|| v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x))))
    }

    /// The units of the band's pair (its first variant's config): the text and figure follow them.
    fn units(&self) -> DisplayUnits {
        self.variants.first().map_or(DisplayUnits::Si, |v| v.sensitivity.display_units)
    }

    /// The band's answer in words (amounts in µm, lengths in mm, worth in %; a US pair in µin
    /// and in with SI after).
    pub fn conclusion(&self) -> String {
        let u = self.units();
        let (m0, m1) = (self.mu[0], self.mu[self.mu.len() - 1]);
        let Some((v, s)) = self.variants.first().and_then(|v| v.shift().map(|s| (v, s))) else {
            return "no variant was evaluated".into();
        };
        let mut text = format!(
            "On `{}`, friction moves the recommended relief from {} (μ = {m0}) to {} \
             (μ = {m1}); {}. The relief is worth {} % of the total p-p bearing force at μ = {m0} and {} % at μ = {m1}.",
            v.variant.name,
            u.relief_text(s.amount_m.0, s.length_m.0, (1, 2)),
            u.relief_text(s.amount_m.1, s.length_m.1, (1, 2)),
            if s.regions_overlap {
                "their 1 % regions overlap, so the move is within the objective's flatness"
            } else {
                "their 1 % regions do not overlap"
            },
            f1(s.worth_percent.0),
            f1(s.worth_percent.1),
        );
        if !s.ok {
            text.push_str(" (one of those optima is not usable: see its status)");
        }
        let usable: Vec<Shift> = self.variants.iter().filter_map(|v| v.shift()).filter(|s| s.ok).collect();
        let apart = usable.iter().filter(|s| !s.regions_overlap).count();
        if let (Some(da), Some(dl)) = (self.shift_range(|s| s.amount_m.1 - s.amount_m.0), self.shift_range(|s| s.length_m.1 - s.length_m.0))
        {
            text.push_str(&format!(
                " Over the {} usable of {} support variants that shift ranges from {} to {} in amount and from {} to {} \
                 in length, and in {apart} of them the two 1 % regions do not overlap.",
                usable.len(),
                self.variants.len(),
                u.small_text(da.0, 1),
                u.small_text(da.1, 1),
                u.mm_text(dl.0, 2),
                u.mm_text(dl.1, 2),
            ));
        }
        if let Some((w0, w1)) = self.shift_range(|s| s.worth_percent.1) {
            text.push_str(&format!(" At μ = {m1} the relief is worth {} to {} % across the band.", f1(w0), f1(w1)));
        }
        text
    }

    /// One block per variant (the CLI's output), then the conclusion.
    pub fn text(&self) -> String {
        let mut s = format!("{}: {} support variants, objective {}\n", self.name, self.variants.len(), self.objective_name);
        let u = self.units();
        for v in &self.variants {
            s.push_str(&format!("{} ({}):\n", v.variant.name, v.variant.what));
            for r in &v.sensitivity.rows {
                s.push_str(&format!(
                    "  μ = {:.3}: optimum {} (1 % region {}, {}), recommended {}, \
                     bearing force {} (involute {}), worth {} %, bound {}, {}\n",
                    r.mu,
                    u.relief_text(r.relief_amount_m, r.relief_length_m, (1, 2)),
                    u.small_range_text(r.region_1pct_amount_m.0, Some(r.region_1pct_amount_m.1), 1),
                    u.mm_range_text(r.region_1pct_length_m.0, Some(r.region_1pct_length_m.1), 2),
                    u.relief_text(r.recommended_amount_m, r.recommended_length_m, (1, 2)),
                    u.force_text(r.recommended_bearing_total_pp_mean_n, 1),
                    u.force_text(involute_total(r), 1),
                    f1(r.relief_worth_percent),
                    r.at_bound,
                    r.status
                ));
            }
        }
        s.push_str(&self.conclusion());
        s.push('\n');
        s
    }

    /// The figure `band`: recommended amount (µm or µin) and roll length (mm or in, the
    /// config's units) against μ, one line per variant.
    pub fn figure(&self) -> Figure {
        let u = self.units();
        let panel = |title: &str, y: &str, f: &dyn Fn(&SensitivityRow) -> f64| {
            let mut p = LinePlot::new(title, "μ_avg (–)", y);
            for (i, v) in self.variants.iter().enumerate() {
                let rows: Vec<&SensitivityRow> = v.sensitivity.rows.iter().filter(|r| r.ok()).collect();
                let (x, y): (Vec<f64>, Vec<f64>) = rows.iter().map(|r| (r.mu, f(r))).unzip();
                p = p.with_series(Series::line(v.variant.name.clone(), x, y).with_markers().with_color(i));
            }
            p
        };
        Figure::Grid(
            Grid::new(
                format!("Recommended relief (shop-holdable point of the 1 % region) against friction over the support band: {}", self.name),
                2,
            )
            .with_panel(panel("recommended amount", &format!("amount at the tip ({})", u.length_unit()), &|r| {
                u.length(r.recommended_amount_m)
            }))
            .with_panel(panel("recommended length", &format!("roll length from the tip ({})", u.big_unit()), &|r| {
                u.big(r.recommended_length_m)
            })),
        )
    }

    fn page(&self) -> Page {
        let u = self.units();
        let (a, l, n) = (u.length_unit(), u.big_unit(), u.force_unit());
        let mut rows = Vec::new();
        for v in &self.variants {
            for r in &v.sensitivity.rows {
                rows.push(vec![
                    v.variant.name.clone(),
                    format!("{:.3}", r.mu),
                    relief_cell(r.relief_amount_m, r.relief_length_m, u),
                    format!("{} / {}", span(r.region_1pct_amount_m, u, true), span(r.region_1pct_length_m, u, false)),
                    relief_cell(r.recommended_amount_m, r.recommended_length_m, u),
                    u.force_cell(r.recommended_bearing_total_pp_mean_n, 1),
                    u.force_cell(involute_total(r), 1),
                    f1(r.relief_worth_percent),
                    r.at_bound.clone(),
                    r.status.clone(),
                ]);
            }
        }
        let what: Vec<Vec<String>> = self
            .variants
            .iter()
            .map(|v| vec![v.variant.name.clone(), v.variant.what.clone(), v.variant.config.display().to_string()])
            .collect();
        let headers = |h: &[&str]| h.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let (opt, region, rec) = (format!("optimum ({a} / {l})"), format!("1 % region ({a} / {l})"), format!("recommended ({a} / {l})"));
        let (frec, finv) = (format!("F̄ LOA + OLOA, recommended ({n})"), format!("involute ({n})"));
        Page::new(format!("Support band: {}", self.name))
            .paragraph(self.description.clone())
            .heading(2, "Answer")
            .paragraph(self.conclusion())
            .assumed(&self.assumed())
            .heading(2, "Variants")
            .table(headers(&["variant", "supports", "config"]), what)
            .heading(2, "Optimum against μ per variant")
            .table(headers(&["variant", "μ_avg (–)", &opt, &region, &rec, &frec, &finv, "worth (%)", "bound", "status"]), rows)
            .paragraph(format!(
                "Amounts at the tip in {a}, roll lengths from the tip in {l}. F̄ is the duty-cycle mean of the p-p pinion \
                 bearing force ({n}) over the objective's torques; the worth is 1 − F̄(recommended)/F̄(involute) at the same μ \
                 (%). The recommended design is the shop-holdable point of the 1 % region (docs/objective.md). Each \
                 variant's row is `gearopt friction-sensitivity` on its config."
            ))
            .figure("band", "Recommended relief against μ_avg, one line per support variant (usable optima only).")
    }

    /// Write `band.csv`, `band.json`, `band.svg/png` and `index.md`/`index.html` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), ReportError> {
        let csv = self.to_csv().map_err(|e| ReportError::Render { path: dir.join("band.csv"), message: e.to_string() })?;
        write_atomic(&dir.join("band.csv"), &csv)?;
        write_atomic(&dir.join("band.json"), self.to_json().as_bytes())?;
        save_figure_default(&self.figure(), &dir.join("band"))?;
        self.page().save(dir)?;
        Ok(())
    }
}
