//! Command-line options shared by the subcommands, and the parsers that turn
//! `10um/s` into SI numbers with an error that names what was expected.

use clap::{Args, ValueEnum};
use poroslide::{
    hydraulic_mobility, oedometric_modulus, parse_quantity, ContactSetup, Film, QuantityKind,
};

fn positive(s: &str, kind: QuantityKind) -> Result<f64, String> {
    let v = parse_quantity(s, kind).map_err(|e| e.to_string())?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be positive, got '{s}'"))
    }
}

fn non_negative(s: &str, kind: QuantityKind) -> Result<f64, String> {
    let v = parse_quantity(s, kind).map_err(|e| e.to_string())?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must not be negative, got '{s}'"))
    }
}

/// Strictly positive length, metres.
pub fn length(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Length)
}
/// Length ≥ 0, metres.
pub fn length_or_zero(s: &str) -> Result<f64, String> {
    non_negative(s, QuantityKind::Length)
}
/// Strictly positive velocity, m/s.
pub fn velocity(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Velocity)
}
/// Strictly positive force, N.
pub fn force(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Force)
}
/// Strictly positive pressure, Pa.
pub fn pressure(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Pressure)
}
/// Strictly positive time, s.
pub fn duration(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Time)
}
/// Time ≥ 0, s.
pub fn time_or_zero(s: &str) -> Result<f64, String> {
    non_negative(s, QuantityKind::Time)
}
/// Strictly positive mobility, m⁴/(N·s).
pub fn mobility(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Mobility)
}
/// Strictly positive permeability, m².
pub fn permeability(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Permeability)
}
/// Strictly positive viscosity, Pa·s.
pub fn viscosity(s: &str) -> Result<f64, String> {
    positive(s, QuantityKind::Viscosity)
}
/// A finite pure number.
pub fn number(s: &str) -> Result<f64, String> {
    parse_quantity(s, QuantityKind::Dimensionless).map_err(|e| e.to_string())
}
/// Number of samples, ≥ 2.
pub fn points(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("expected a whole number of points (>= 2), got '{s}'"))?;
    if n < 2 {
        return Err(format!("at least 2 points are needed, got {n}"));
    }
    if n > 10_000_000 {
        return Err(format!("at most 10000000 points, got {n}"));
    }
    Ok(n)
}

/// Film, probe and load. Unset values come from the built-in film (`--film`,
/// default `pdma`); explicit ones override it.
#[derive(Debug, Clone, Args)]
pub struct SetupArgs {
    /// Built-in film to start from.
    #[arg(long, default_value = "pdma", help_heading = "Film, probe and load")]
    pub film: String,
    /// Swollen film thickness e0 (e.g. 1.5um).
    #[arg(long, value_parser = length, help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub thickness: Option<f64>,
    /// Drained oedometric modulus E (e.g. 27MPa).
    #[arg(long, value_parser = pressure, conflicts_with_all = ["shear_modulus", "poisson_ratio"], help_heading = "Film, probe and load")]
    pub modulus: Option<f64>,
    /// Shear modulus G of the drained network (with --poisson-ratio gives E = 2G(1-ν)/(1-2ν)).
    #[arg(long, value_parser = pressure, requires = "poisson_ratio", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub shear_modulus: Option<f64>,
    /// Drained Poisson ratio ν (with --shear-modulus).
    #[arg(long, value_parser = number, requires = "shear_modulus", allow_hyphen_values = true, help_heading = "Film, probe and load")]
    pub poisson_ratio: Option<f64>,
    /// Hydraulic mobility κ = Dp/η in m^4/(N s) (e.g. 9.2e-18).
    #[arg(long, value_parser = mobility, conflicts_with_all = ["permeability", "viscosity"], help_heading = "Film, probe and load")]
    pub mobility: Option<f64>,
    /// Permeability Dp of the network (e.g. 0.01nm^2; with --viscosity gives κ).
    #[arg(long, value_parser = permeability, requires = "viscosity", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub permeability: Option<f64>,
    /// Solvent viscosity η (e.g. 1mPa.s; with --permeability).
    #[arg(long, value_parser = viscosity, requires = "permeability", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub viscosity: Option<f64>,
    /// Probe (sphere) radius R.
    #[arg(long, value_parser = length, default_value = "25.9mm", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub radius: f64,
    /// Normal load F.
    #[arg(long, value_parser = force, default_value = "200mN", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub load: f64,
}

impl SetupArgs {
    /// The validated film, probe and load.
    pub fn setup(&self) -> anyhow::Result<(ContactSetup, String)> {
        let base = Film::preset(&self.film).map_err(|e| anyhow::anyhow!("--film: {e}"))?;
        let mut label = format!("{} (built-in)", self.film.to_uppercase());
        let mut customised = false;
        let thickness = self
            .thickness
            .inspect(|_| customised = true)
            .unwrap_or(base.thickness_m);
        let modulus = match (self.modulus, self.shear_modulus, self.poisson_ratio) {
            (Some(e), _, _) => {
                customised = true;
                e
            }
            (None, Some(g), Some(nu)) => {
                customised = true;
                oedometric_modulus(g, nu)
                    .map_err(|e| anyhow::anyhow!("--shear-modulus/--poisson-ratio: {e}"))?
            }
            _ => base.modulus_pa,
        };
        let mobility = match (self.mobility, self.permeability, self.viscosity) {
            (Some(k), _, _) => {
                customised = true;
                k
            }
            (None, Some(dp), Some(eta)) => {
                customised = true;
                hydraulic_mobility(dp, eta)
                    .map_err(|e| anyhow::anyhow!("--permeability/--viscosity: {e}"))?
            }
            _ => base.mobility_m4_per_n_s,
        };
        if customised {
            label = format!("custom (from {} with overrides)", self.film.to_uppercase());
        }
        let film = Film::new(thickness, modulus, mobility)?;
        let setup = ContactSetup::new(film, self.radius, self.load)?;
        Ok((setup, label))
    }
}

/// Which contact model drives a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelChoice {
    /// Circular contact following the indentation law (valid for Pe0 <= 1).
    Circular,
    /// Approximate high-Pe law P34 relaxing to a given steady radius (--steady-radius).
    Approx,
}

/// Where time series go.
#[derive(Debug, Clone, Args)]
pub struct OutputArgs {
    /// Write the CSV to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<std::path::PathBuf>,
    /// Print the whole report as JSON instead of CSV.
    #[arg(long)]
    pub json: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers_reject_what_the_contract_lists() {
        for bad in ["-1mN", "nan", "1e400", "0mN", "5mm", "abc"] {
            assert!(force(bad).is_err(), "{bad}");
        }
        assert!(length("0um").is_err());
        assert_eq!(length_or_zero("0um").unwrap(), 0.0);
        assert!(points("1").is_err());
        assert!(points("2.5").is_err());
        assert_eq!(points("301").unwrap(), 301);
    }
}
