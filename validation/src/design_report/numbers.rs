//! Every number of the page's tables, shown in convenient units and collected for
//! `numbers.csv` in SI units under a stable key.

use crate::doc::Document;

/// The SI unit of a quantity and the unit it is shown in.
#[derive(Debug, Clone, Copy)]
pub(super) struct Unit {
    /// SI unit, as in `numbers.csv` (`""` for a ratio or a count).
    pub si: &'static str,
    /// Unit shown on the page.
    pub shown: &'static str,
    /// Shown value = SI value × scale.
    pub scale: f64,
}

const fn unit(si: &'static str, shown: &'static str, scale: f64) -> Unit {
    Unit { si, shown, scale }
}

pub(super) const NONE: Unit = unit("", "", 1.0);
pub(super) const KELVIN: Unit = unit("K", "K", 1.0);
pub(super) const MICROMETRE: Unit = unit("m", "µm", 1e6);
pub(super) const MILLISECOND: Unit = unit("s", "ms", 1e3);
pub(super) const MICROSECOND: Unit = unit("s", "µs", 1e6);
pub(super) const MICRONEWTON: Unit = unit("N", "µN", 1e6);
pub(super) const NEWTON_PER_M: Unit = unit("N/m", "N/m", 1.0);
pub(super) const MILLIWATT: Unit = unit("W", "mW", 1e3);
pub(super) const MILLIAMPERE: Unit = unit("A", "mA", 1e3);
pub(super) const OHM: Unit = unit("ohm", "Ω", 1.0);
pub(super) const VOLT: Unit = unit("V", "V", 1.0);
pub(super) const HERTZ: Unit = unit("Hz", "Hz", 1.0);
pub(super) const PER_METRE: Unit = unit("1/m", "1/m", 1.0);
pub(super) const PER_SECOND: Unit = unit("1/s", "1/s", 1.0);
pub(super) const DEGREE: Unit = unit("rad", "°", 180.0 / std::f64::consts::PI);
pub(super) const W_PER_M3K: Unit = unit("W/(m3 K)", "W/(m³·K)", 1.0);
pub(super) const W_PER_M3: Unit = unit("W/m3", "W/m³", 1.0);
pub(super) const W_PER_MK: Unit = unit("W/(m K)", "W/(m·K)", 1.0);
pub(super) const M2_PER_S: Unit = unit("m2/s", "m²/s", 1.0);
pub(super) const KG_PER_M3: Unit = unit("kg/m3", "kg/m³", 1.0);
pub(super) const J_PER_KGK: Unit = unit("J/(kg K)", "J/(kg·K)", 1.0);
pub(super) const OHM_M: Unit = unit("ohm m", "Ω·m", 1.0);
pub(super) const GIGAPASCAL: Unit = unit("Pa", "GPa", 1e-9);
pub(super) const PER_KELVIN: Unit = unit("1/K", "1/K", 1.0);

/// One number of a table: by the closed form and, where the finite volumes give it
/// too, by them.
#[derive(Debug, Clone)]
pub(super) struct Quantity {
    /// Key in `numbers.csv`; the key of `etact summary --json` where it has one (dotted
    /// for nested objects, `.0` for the first element of an array).
    pub key: String,
    /// What it is, as on the page.
    pub label: String,
    /// Its unit.
    pub unit: Unit,
    /// The value from the closed form (or the input), SI.
    pub analytic: f64,
    /// The value from the finite volumes, SI, where they give one.
    pub fv: Option<f64>,
}

impl Quantity {
    /// A number that only the closed form (or the input) gives.
    pub(super) fn one(
        key: impl Into<String>,
        label: impl Into<String>,
        unit: Unit,
        v: f64,
    ) -> Self {
        Self {
            key: key.into(),
            label: label.into(),
            unit,
            analytic: v,
            fv: None,
        }
    }

    /// A number given by both solvers.
    pub(super) fn both(
        key: impl Into<String>,
        label: impl Into<String>,
        unit: Unit,
        analytic: f64,
        fv: f64,
    ) -> Self {
        Self {
            fv: Some(fv),
            ..Self::one(key, label, unit, analytic)
        }
    }

    /// The value as shown, in the shown unit.
    pub(super) fn shown(&self, v: f64) -> String {
        sig(v * self.unit.scale, 5)
    }
}

/// The numbers of the page, in the order of its tables.
#[derive(Debug, Default)]
pub(super) struct Numbers {
    rows: Vec<Quantity>,
}

impl Numbers {
    /// Records `quantities` for the CSV and adds them to the page as a table
    /// "quantity · analytical · finite volumes · unit" (the FV column only if one of
    /// them has an FV value).
    pub(super) fn table(&mut self, doc: &mut Document, quantities: Vec<Quantity>) {
        let with_fv = quantities.iter().any(|q| q.fv.is_some());
        let rows = quantities
            .iter()
            .map(|q| {
                let mut r = vec![q.label.clone(), q.shown(q.analytic)];
                if with_fv {
                    r.push(q.fv.map_or_else(|| "—".to_string(), |v| q.shown(v)));
                }
                r.push(q.unit.shown.to_string());
                r
            })
            .collect();
        if with_fv {
            doc.table(&["quantity", "analytical", "finite volumes", "unit"], rows);
        } else {
            doc.table(&["quantity", "value", "unit"], rows);
        }
        self.rows.extend(quantities);
    }

    /// Records numbers shown in a table of another layout.
    pub(super) fn record(&mut self, quantities: impl IntoIterator<Item = Quantity>) {
        self.rows.extend(quantities);
    }

    /// `numbers.csv`: `key,unit,analytic,fv`, full precision, SI units; `fv` empty where
    /// the finite volumes give no value.
    pub(super) fn csv(&self) -> String {
        let mut s = String::from("key,unit,analytic,fv\n");
        for q in &self.rows {
            let fv = q.fv.map_or_else(String::new, |v| format!("{v:e}"));
            s.push_str(&format!(
                "{},{},{:e},{fv}\n",
                q.key,
                q.unit.si.replace(',', ";"),
                q.analytic
            ));
        }
        s
    }
}

/// `v` to `digits` significant digits: fixed notation from 1e-3 to 1e6, scientific
/// outside; a value that rounds to an integer (a count, an input such as 60 µm)
/// without its zero decimals.
pub(crate) fn sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if (-3..6).contains(&magnitude) {
        let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
        let s = format!("{v:.decimals$}");
        match s.split_once('.') {
            Some((whole, frac)) if frac.bytes().all(|b| b == b'0') => whole.to_string(),
            _ => s,
        }
    } else {
        format!("{v:.*e}", digits.saturating_sub(1))
    }
}

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(260.40229, 5), "260.40");
        assert_eq!(sig(0.0020754, 4), "0.002075");
        assert_eq!(sig(2.3071e-6, 3), "2.31e-6");
        assert_eq!(sig(-1.5e7, 2), "-1.5e7");
        assert_eq!(sig(0.0, 5), "0");
        assert_eq!(sig(60e-6 * 1e6, 5), "60");
        assert_eq!(sig(2.5e6, 3), "2.50e6");
    }
}
