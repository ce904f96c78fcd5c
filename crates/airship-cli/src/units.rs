//! A speed as the user wrote it: the value in m/s for the model, and a label in the user's unit
//! for titles and headers ("25 kt (12.86 m/s)").

/// A parsed `--speed`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedArg {
    pub m_s: f64,
    /// The user's text when it carried a unit other than m/s.
    unit_text: Option<String>,
}

impl SpeedArg {
    pub fn label(&self) -> String {
        match &self.unit_text {
            Some(t) => format!("{t} ({} m/s)", round_sig(self.m_s, 4)),
            None => format!("{} m/s", self.m_s),
        }
    }
}

/// `x` rounded to `n` significant digits, printed without trailing noise.
fn round_sig(x: f64, n: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let p = 10f64.powi(n - 1 - x.abs().log10().floor() as i32);
    (x * p).round() / p
}

pub fn parse_speed_arg(s: &str) -> Result<SpeedArg, String> {
    let m_s = crate::input::parse_speed(s)?;
    let t = s.trim();
    let unit_text = ["kt", "km/h"]
        .iter()
        .find_map(|u| t.strip_suffix(u).map(|n| format!("{} {u}", n.trim())));
    Ok(SpeedArg { m_s, unit_text })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_keep_the_users_unit() {
        assert_eq!(
            parse_speed_arg("25kt").unwrap().label(),
            "25 kt (12.86 m/s)"
        );
        assert_eq!(parse_speed_arg("12.5").unwrap().label(), "12.5 m/s");
        assert_eq!(
            parse_speed_arg("90 km/h").unwrap().label(),
            "90 km/h (25 m/s)"
        );
    }
}
