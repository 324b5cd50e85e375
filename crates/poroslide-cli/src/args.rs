//! Command-line options shared by the subcommands, and the parsers that turn
//! `10um/s` into SI numbers with an error that names what was expected.

use clap::{Args, ValueEnum};
use poroslide::{parse_quantity, units::QuantityKind, ContactSetup};

/// The option being parsed: its id (the name of its range in [`poroslide::limits`]),
/// and a refusal of `value` for it that names the option, as clap's own errors do.
fn ranged_option<'a>(
    cmd: &'a clap::Command,
    arg: Option<&'a clap::Arg>,
    value: &'a std::ffi::OsStr,
) -> (
    &'a str,
    std::borrow::Cow<'a, str>,
    impl Fn(String) -> clap::Error + 'a,
) {
    let id = arg.map_or("", |a| a.get_id().as_str());
    let text = value.to_string_lossy();
    let shown = poroslide::limits::shorten(&text, 80);
    let refuse = move |message: String| {
        let option = arg.map_or_else(|| id.to_string(), |a| a.to_string());
        clap::Error::raw(
            clap::error::ErrorKind::ValueValidation,
            format!("invalid value '{shown}' for '{option}': {message}\n"),
        )
        .with_cmd(cmd)
    };
    (id, text, refuse)
}

/// The value parser of every dimensional option: reads a number with a unit (a bare
/// number is SI) and checks it against the supported range of the option's name
/// in [`poroslide::limits`] (`--static-time` has the range `static_time`), so that
/// the option and the file key of the same name share one range.
#[derive(Debug, Clone, Copy)]
pub struct Ranged;

impl clap::builder::TypedValueParser for Ranged {
    type Value = f64;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<f64, clap::Error> {
        let (id, text, refuse) = ranged_option(cmd, arg, value);
        let limit = poroslide::limits::quantity_named(id)
            .ok_or_else(|| refuse(format!("no supported range is defined for '{id}'")))?;
        limit.parse(&text).map_err(|e| refuse(e.to_string()))
    }
}

/// A finite pure number.
pub fn number(s: &str) -> Result<f64, String> {
    parse_quantity(s, QuantityKind::Dimensionless).map_err(|e| e.to_string())
}

/// The value parser of every whole-number option: reads a whole number and checks it
/// against the supported range of the option's name in [`poroslide::limits`]
/// (`--line-harmonics` has the range `line_harmonics`; the sweeps' `--points` has
/// the id `sweep_points`), like [`Ranged`] for quantities.
#[derive(Debug, Clone, Copy)]
pub struct Counted;

impl clap::builder::TypedValueParser for Counted {
    type Value = usize;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<usize, clap::Error> {
        let (id, text, refuse) = ranged_option(cmd, arg, value);
        let limit = poroslide::limits::count_named(id)
            .ok_or_else(|| refuse(format!("no supported range is defined for '{id}'")))?;
        let n = limit.parse(&text).map_err(|e| refuse(e.to_string()))?;
        usize::try_from(n).map_err(|_| refuse(format!("{n} does not fit this machine's word")))
    }
}

/// A seed of the noise generator, within [`poroslide::limits::SEED`].
pub fn seed(s: &str) -> Result<u64, String> {
    poroslide::limits::SEED
        .parse(s)
        .map_err(|e| format!("the seed: {e}"))
}

/// Number of samples of a run, within [`poroslide::limits::POINTS`].
pub fn points(s: &str) -> Result<usize, String> {
    poroslide::limits::POINTS
        .parse(s)
        .map(|n| n as usize)
        .map_err(|e| e.to_string())
}

/// One side of a pair `N` or `NxM` (`--grid`, `--frame-size`), within `limit`.
pub fn side_pair(s: &str, limit: &poroslide::limits::CountLimit) -> Result<(usize, usize), String> {
    let parse = |t: &str| -> Result<usize, String> {
        limit
            .parse(t)
            .map(|n| n as usize)
            .map_err(|e| format!("{e} (as N or NxM)"))
    };
    match s.split_once(['x', 'X']) {
        Some((a, b)) => Ok((parse(a)?, parse(b)?)),
        None => parse(s).map(|n| (n, n)),
    }
}

/// Film, probe and load. Unset values come from the built-in film (`--film`,
/// default `pdma`); explicit ones override it.
#[derive(Debug, Clone, Args)]
pub struct SetupArgs {
    /// Built-in film to start from.
    #[arg(long, default_value = "pdma", help_heading = "Film, probe and load")]
    pub film: String,
    /// Swollen film thickness e0 (e.g. 1.5um).
    #[arg(long, value_parser = Ranged, help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub thickness: Option<f64>,
    /// Drained oedometric modulus E (e.g. 27MPa).
    #[arg(long, value_parser = Ranged, conflicts_with_all = ["shear_modulus", "poisson_ratio"], help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub modulus: Option<f64>,
    /// Shear modulus G of the drained network (with --poisson-ratio gives E = 2G(1-ν)/(1-2ν)).
    #[arg(long, value_parser = Ranged, requires = "poisson_ratio", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub shear_modulus: Option<f64>,
    /// Drained Poisson ratio ν (with --shear-modulus).
    #[arg(long, value_parser = Ranged, requires = "shear_modulus", allow_hyphen_values = true, help_heading = "Film, probe and load")]
    pub poisson_ratio: Option<f64>,
    /// Hydraulic mobility κ = Dp/η in m^4/(N s) (e.g. 9.2e-18).
    #[arg(long, value_parser = Ranged, conflicts_with_all = ["permeability", "viscosity"], help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub mobility: Option<f64>,
    /// Permeability Dp of the network (e.g. 0.01nm^2; with --viscosity gives κ).
    #[arg(long, value_parser = Ranged, requires = "viscosity", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub permeability: Option<f64>,
    /// Solvent viscosity η (e.g. 1mPa.s; with --permeability).
    #[arg(long, value_parser = Ranged, requires = "permeability", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub viscosity: Option<f64>,
    /// Probe (sphere) radius R.
    #[arg(long, value_parser = Ranged, default_value = "25.9mm", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub radius: f64,
    /// Normal load F.
    #[arg(long, value_parser = Ranged, default_value = "200mN", help_heading = "Film, probe and load", allow_hyphen_values = true)]
    pub load: f64,
}

impl SetupArgs {
    /// The validated film, probe and load.
    pub fn setup(&self) -> anyhow::Result<(ContactSetup, String)> {
        // clap enforces the pairs and conflicts; the library combines them
        let spec = poroslide::FilmSpec {
            preset: Some(self.film.clone()),
            thickness_m: self.thickness,
            modulus_pa: self.modulus,
            shear_modulus_pa: self.shear_modulus,
            poisson_ratio: self.poisson_ratio,
            mobility_m4_per_n_s: self.mobility,
            permeability_m2: self.permeability,
            viscosity_pa_s: self.viscosity,
        };
        let film = spec.resolve().map_err(|e| match e {
            poroslide::ParameterError::UnknownFilm { .. } => anyhow::anyhow!("--film: {e}"),
            poroslide::ParameterError::PoissonRatio { .. } => {
                anyhow::anyhow!("--shear-modulus/--poisson-ratio: {e}")
            }
            poroslide::ParameterError::NotPositive {
                name: "permeability" | "viscosity",
                ..
            } => anyhow::anyhow!("--permeability/--viscosity: {e}"),
            poroslide::ParameterError::NotPositive {
                name: "shear modulus",
                ..
            } => anyhow::anyhow!("--shear-modulus/--poisson-ratio: {e}"),
            // a derived quantity out of range names the options it came from
            poroslide::ParameterError::OutOfRange {
                name: "modulus", ..
            } if self.shear_modulus.is_some() => {
                anyhow::anyhow!("--shear-modulus/--poisson-ratio give E = 2G(1-ν)/(1-2ν): {e}")
            }
            poroslide::ParameterError::OutOfRange {
                name: "mobility", ..
            } if self.permeability.is_some() => {
                anyhow::anyhow!("--permeability/--viscosity give κ = k/η: {e}")
            }
            poroslide::ParameterError::OutOfRange { name, .. } => anyhow::anyhow!("--{name}: {e}"),
            e => anyhow::Error::from(e),
        })?;
        let label = if spec.is_customised() {
            format!("custom (from {} with overrides)", self.film.to_uppercase())
        } else {
            format!("{} (built-in)", self.film.to_uppercase())
        };
        let setup = ContactSetup::new(film, self.radius, self.load).map_err(|e| match e {
            poroslide::ParameterError::OutOfRange { name, .. } => anyhow::anyhow!("--{name}: {e}"),
            e => anyhow::Error::from(e),
        })?;
        Ok((setup, label))
    }

    /// The film, probe and load options given on the command line
    /// (`--modulus 1Pa --load 200mN`), for errors about a quantity they determine.
    fn given(&self) -> String {
        use crate::output::si;
        let options = [
            ("--thickness", self.thickness, "m"),
            ("--modulus", self.modulus, "Pa"),
            ("--shear-modulus", self.shear_modulus, "Pa"),
            ("--poisson-ratio", self.poisson_ratio, ""),
            ("--mobility", self.mobility, "m^4/(N s)"),
            ("--permeability", self.permeability, "m^2"),
            ("--viscosity", self.viscosity, "Pa s"),
            ("--radius", Some(self.radius), "m"),
            ("--load", Some(self.load), "N"),
        ];
        options
            .iter()
            .filter_map(|(name, v, unit)| v.map(|v| format!("{name} {}", si(v, unit))))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// A sliding velocity whose Péclet number `Pe0 = τ v/a0` on `setup` is within
    /// [`poroslide::limits::PECLET`], and a start radius within 10 a0 (the models'
    /// domain): the error names the options that make them, before anything is
    /// solved.
    pub fn check_sliding(
        &self,
        setup: &ContactSetup,
        velocity_m_per_s: f64,
        initial_radius_m: Option<f64>,
    ) -> anyhow::Result<()> {
        use crate::output::{si, significant};
        let scales = setup.scales();
        let pe0 = scales.peclet(velocity_m_per_s);
        if !poroslide::limits::PECLET.contains(pe0) {
            anyhow::bail!(
                "--velocity {}/s gives Pe0 = τv/a0 = {} on this film ({}: a0 = {}, τ = {}), \
                 outside the models' range {}",
                si(velocity_m_per_s, "m"),
                significant(pe0, 4),
                self.given(),
                si(scales.a0_m, "m"),
                si(scales.tau_s, "s"),
                poroslide::limits::PECLET.range_text()
            );
        }
        if let Some(a) = initial_radius_m {
            let abar = a / scales.a0_m;
            if !(abar > 0.0 && abar <= 10.0) {
                anyhow::bail!(
                    "--initial-radius {} is {} a0 on this film ({}: a0 = {}), above the \
                     models' 10 a0",
                    si(a, "m"),
                    significant(abar, 4),
                    self.given(),
                    si(scales.a0_m, "m")
                );
            }
        }
        Ok(())
    }
}

/// Which contact model drives a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelChoice {
    /// The best model available: the numerical non-circular model (exact circular law where the circle is admissible).
    Auto,
    /// Numerical non-circular contact model of the paper's SI, at any Pe0 (also: si).
    #[value(alias = "si")]
    Numerical,
    /// Circular contact following the indentation law (valid for Pe0 <= 1).
    Circular,
    /// Approximate high-Pe law P34 relaxing to the steady radius (--steady-radius, or the numerical model's; also: approximate).
    #[value(alias = "approximate")]
    Approx,
    /// Free contact line (MODEL.md §10): the whole line free inside the footprint, the admissible line of largest area; answers where the SI's family has no admissible shape.
    Free,
}

/// Whether the edge criterion is checked on the whole contact line or on the axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScopeChoice {
    /// Every point of the contact line (default).
    Contour,
    /// Only the leading and trailing points on the sliding axis y = 0.
    Axis,
}

/// Knobs of the numerical contact model (MODEL.md section 7).
#[derive(Debug, Clone, Args)]
pub struct SolverArgs {
    /// Edge band w̄ in units of a0 over which the contact stress must stay >= 0 (MODEL.md §7, criterion 3).
    #[arg(long, value_parser = Ranged, default_value = "0.01", allow_hyphen_values = true, help_heading = "Numerical model")]
    pub edge_band: f64,
    /// Where the edge criterion is checked.
    #[arg(
        long,
        value_enum,
        default_value = "contour",
        help_heading = "Numerical model"
    )]
    pub edge_scope: ScopeChoice,
    /// Number of harmonics N of the pore-pressure series.
    #[arg(long, value_parser = Counted, default_value = "24", allow_hyphen_values = true, help_heading = "Numerical model")]
    pub harmonics: usize,
    /// Free line (--model free): spline nodes K on the free arc of the contact line.
    #[arg(long, value_parser = Counted, default_value = "16", allow_hyphen_values = true, help_heading = "Free line model")]
    pub line_nodes: usize,
    /// Free line (--model free): harmonics of its pore-pressure series (>= line nodes + 8).
    #[arg(long, value_parser = Counted, default_value = "60", allow_hyphen_values = true, help_heading = "Free line model")]
    pub line_harmonics: usize,
}

impl SolverArgs {
    /// The numerical model's configuration.
    pub fn config(&self) -> poroslide::NumericalConfig {
        let defaults = poroslide::NumericalConfig::default();
        poroslide::NumericalConfig {
            harmonics: self.harmonics,
            collocation_points: 6 * (self.harmonics + 1),
            edge: poroslide::physics::edge::EdgeCriterion::new(
                self.edge_band,
                match self.edge_scope {
                    ScopeChoice::Contour => poroslide::physics::edge::EdgeScope::Contour,
                    ScopeChoice::Axis => poroslide::physics::edge::EdgeScope::Axis,
                },
            ),
            ..defaults
        }
    }

    /// The numerical model.
    pub fn model(&self) -> anyhow::Result<poroslide::numerical::NumericalModel> {
        Ok(poroslide::numerical::NumericalModel::new(self.config())?)
    }

    /// The free-line model's configuration (same band and scope as the SI model).
    pub fn free_config(&self) -> poroslide::FreeConfig {
        poroslide::FreeConfig {
            nodes: self.line_nodes,
            harmonics: self.line_harmonics,
            edge: self.config().edge,
            ..poroslide::FreeConfig::default()
        }
    }

    /// The model `choice` with these solver options; `steady_abar` is the
    /// approximate model's given steady radius in units of `a0` (`--steady-radius`).
    pub fn spec(
        &self,
        choice: ModelChoice,
        steady_abar: Option<f64>,
    ) -> anyhow::Result<poroslide::ModelSpec> {
        use poroslide::ModelSpec;
        if steady_abar.is_some() && choice != ModelChoice::Approx {
            anyhow::bail!("--steady-radius is only used by --model approx");
        }
        Ok(match choice {
            ModelChoice::Auto | ModelChoice::Numerical => ModelSpec::Si(self.config()),
            ModelChoice::Circular => ModelSpec::Circular,
            ModelChoice::Approx => ModelSpec::Approximate {
                steady_abar,
                si: self.config(),
            },
            // the edge band's range starts above zero (`poroslide::limits::EDGE_BAND`)
            ModelChoice::Free => {
                let config = self.free_config();
                config
                    .validate()
                    .map_err(|e| anyhow::anyhow!("--line-nodes/--line-harmonics: {e}"))?;
                ModelSpec::Free(config)
            }
        })
    }
}

fn one_peclet(s: &str) -> Result<f64, String> {
    poroslide::limits::PECLET.parse(s).map_err(|e| {
        format!("Pe0: {e} (the models' validated range; the paper saw cavitation above 10)")
    })
}

/// A Péclet number `6` or a range `2:12`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PecletRange {
    /// First value.
    pub start: f64,
    /// Last value (= start for a single value).
    pub end: f64,
}

/// Parse `6` or `2:12`.
pub fn peclet_range(s: &str) -> Result<PecletRange, String> {
    match s.split_once(':') {
        Some((a, b)) => {
            let (start, end) = (one_peclet(a)?, one_peclet(b)?);
            if end <= start {
                return Err(format!("a Pe0 range goes upwards, got {s}"));
            }
            Ok(PecletRange { start, end })
        }
        None => {
            let v = one_peclet(s)?;
            Ok(PecletRange { start: v, end: v })
        }
    }
}

impl PecletRange {
    /// The values: one, or `points` uniformly spaced including both ends.
    pub fn values(&self, points: usize) -> Vec<f64> {
        if self.start == self.end {
            vec![self.start]
        } else {
            poroslide::Protocol::uniform_times(self.start, self.end, points)
        }
    }
}

/// What a sweep of steady states (`steady`, `stiction-map`) adds to its states and
/// how it solves and writes them.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Add the tension of each steady state (MODEL.md §4): the most tensile contact stress and the lowest pore pressure over the contact, reduced and in MPa, and where they sit.
    #[arg(long)]
    pub cavitation: bool,
    #[command(flatten)]
    pub friction: FrictionArgs,
    #[command(flatten)]
    pub setup: SetupArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The friction law of MODEL.md §11, `Ft = c · Ft_poro + A τ_i(v)` with
/// `τ_i(v) = τ_0 + β ln(v/v_ref)`. With none of these options the outputs are
/// exactly those without the law (no `ft_poro_n`/`ft_interfacial_n` columns).
#[derive(Debug, Clone, Default, Args)]
pub struct FrictionArgs {
    /// Interfacial shear stress τ_0 at the reference velocity (e.g. 20kPa): adds A·τ_i(v) to the friction, A the model's contact area (MODEL.md §11).
    #[arg(long, value_parser = Ranged, allow_hyphen_values = true, help_heading = "Friction law (MODEL.md §11)")]
    pub interfacial_stress: Option<f64>,
    /// Slope β of the interfacial stress against ln v: τ_i(v) = τ_0 + β ln(v/v_ref) (e.g. 5kPa; default 0).
    #[arg(long, value_parser = Ranged, allow_hyphen_values = true, help_heading = "Friction law (MODEL.md §11)")]
    pub interfacial_log_slope: Option<f64>,
    /// Reference velocity v_ref of τ_0 (default 1um/s).
    #[arg(long, value_parser = Ranged, allow_hyphen_values = true, help_heading = "Friction law (MODEL.md §11)")]
    pub interfacial_reference_velocity: Option<f64>,
    /// Prefactor c of the poroelastic friction law P28 (default 1).
    #[arg(long, value_parser = Ranged, allow_hyphen_values = true, help_heading = "Friction law (MODEL.md §11)")]
    pub friction_prefactor: Option<f64>,
}

impl FrictionArgs {
    /// The law, or `None` when no option is given.
    pub fn law(&self) -> anyhow::Result<Option<poroslide::InterfacialFriction>> {
        Ok(poroslide::InterfacialFriction::from_options(
            self.friction_prefactor,
            self.interfacial_stress,
            self.interfacial_log_slope,
            self.interfacial_reference_velocity,
        )?)
    }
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
    /// Also draw the result to this image (.png or .svg).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<std::path::PathBuf>,
    /// Resolution of a --plot PNG in dots per inch (50 to 600; SVG is vector).
    #[arg(long, value_parser = dpi, default_value = "200", value_name = "DPI", allow_hyphen_values = true)]
    pub dpi: u32,
}

/// `--dpi`: dots per inch of a PNG, within [`poroslide::limits::DPI`].
pub fn dpi(s: &str) -> Result<u32, String> {
    poroslide::limits::DPI
        .parse(s)
        .map(|d| d as u32)
        .map_err(|e| format!("dots per inch: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers_reject_what_the_contract_lists() {
        assert!(points("1").is_err());
        assert!(points("2.5").is_err());
        assert_eq!(points("301").unwrap(), 301);
        assert!(seed("-1").unwrap_err().contains("the seed"));
        assert_eq!(seed("18446744073709551615").unwrap(), u64::MAX);
    }
}
