//! Command-line arguments.

use hipwear::params::Params;

/// The help text.
pub const USAGE: &str = "\
hipwear: polyethylene wear and creep of a metal-on-polyethylene hip (Askari & Andersen 2019)

USAGE:
    hipwear simulate [--json] [--cycles N] [--params FILE] [--set NAME=VALUE]...
    hipwear describe [--xml | --html]
    hipwear cycle builtin_walking
    hipwear help

simulate   runs the builtin walking cycle (MODEL.md section 9) with the paper's implant and
           prints the summary next to the paper's figures
  --json           print the summary as one JSON object on stdout, nothing else
  --cycles N       number of walking cycles to simulate (default 1)
  --params FILE    parameters from a TOML (.toml) or JSON (.json) file
  --set NAME=VALUE set one parameter: SI number, or with a unit suffix (45deg, 28mm, 80um,
                   0.5GPa), or an item name for enumerations (wear_law=kang2009); applied
                   after --params; repeatable
describe   lists every parameter with its unit and default
  --xml            print the FMU's modelDescription.xml instead (generated from the
                   variable table; see modelDescription/README.md)
  --html           print the FMU's documentation page (documentation/index.html)
cycle      prints a builtin cycle as CSV at 1 ms (time, loads in N, angles in deg)
";

/// What to run.
pub enum Command {
    /// `hipwear help`.
    Help,
    /// `hipwear describe` (with `--xml`: the FMU's model description; `--html`: its
    /// documentation page).
    Describe {
        /// What to print.
        format: DescribeFormat,
    },
    /// `hipwear cycle builtin_walking`: the builtin cycle as a CSV table at 1 ms.
    Cycle,
    /// `hipwear simulate ...`.
    Simulate(Box<SimulateArgs>),
}

/// What `hipwear describe` prints.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum DescribeFormat {
    /// The parameter table.
    Text,
    /// `modelDescription.xml`.
    Xml,
    /// The FMU's `documentation/index.html`.
    Html,
}

/// Options of `hipwear simulate`.
pub struct SimulateArgs {
    /// Print JSON instead of the table.
    pub json: bool,
    /// Number of cycles.
    pub cycles: f64,
    /// The validated parameters.
    pub params: Params,
}

fn read_params_file(path: &str) -> Result<Params, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read the parameter file {path}: {e}"))?;
    let parsed = if path.ends_with(".json") {
        Params::from_json_str(&text)
    } else if path.ends_with(".toml") {
        Params::from_toml_str(&text)
    } else {
        return Err(format!("the parameter file {path} must end in .toml or .json"));
    };
    parsed.map_err(|e| format!("in the parameter file {path}: {e}"))
}

/// Parses the arguments after the program name.
pub fn parse(argv: &[String]) -> Result<Command, String> {
    let Some(command) = argv.first() else {
        return Err("no command given; use `hipwear simulate`".into());
    };
    let rest = &argv[1..];
    match command.as_str() {
        "help" | "--help" | "-h" => Ok(Command::Help),
        "describe" => match rest {
            [] => Ok(Command::Describe {
                format: DescribeFormat::Text,
            }),
            [flag] if flag == "--xml" => Ok(Command::Describe {
                format: DescribeFormat::Xml,
            }),
            [flag] if flag == "--html" => Ok(Command::Describe {
                format: DescribeFormat::Html,
            }),
            [extra, ..] => Err(format!("`describe` takes `--xml` or `--html`, but got `{extra}`")),
        },
        "cycle" => match rest {
            [name] if name == "builtin_walking" => Ok(Command::Cycle),
            _ => Err("`cycle` takes the name of a builtin cycle: builtin_walking".into()),
        },
        "simulate" => parse_simulate(rest).map(|a| Command::Simulate(Box::new(a))),
        other => Err(format!(
            "unknown command `{other}`; the commands are simulate, describe, help"
        )),
    }
}

fn parse_simulate(rest: &[String]) -> Result<SimulateArgs, String> {
    let mut json = false;
    let mut cycles = 1.0;
    let mut params_file: Option<String> = None;
    let mut sets: Vec<(String, String)> = Vec::new();
    let mut it = rest.iter();
    while let Some(arg) = it.next() {
        let mut value = |flag: &str| it.next().cloned().ok_or_else(|| format!("`{flag}` needs a value"));
        match arg.as_str() {
            "--json" => json = true,
            "--cycles" => {
                let text = value("--cycles")?;
                cycles = text
                    .parse::<f64>()
                    .ok()
                    .filter(|c| c.is_finite() && *c > 0.0 && *c <= 1e4)
                    .ok_or_else(|| format!("`--cycles` needs a number of cycles between 0 and 10000, not `{text}`"))?;
            }
            "--params" => params_file = Some(value("--params")?),
            "--set" => {
                let text = value("--set")?;
                let (name, v) = text
                    .split_once('=')
                    .ok_or_else(|| format!("`--set {text}` must have the form NAME=VALUE"))?;
                sets.push((name.trim().to_string(), v.trim().to_string()));
            }
            other => return Err(format!("unknown option `{other}` for `simulate`")),
        }
    }
    let mut params = match &params_file {
        Some(path) => read_params_file(path)?,
        None => Params::default(),
    };
    for (name, v) in &sets {
        params
            .set_from_str(name, v)
            .map_err(|e| format!("--set {name}={v}: {e}"))?;
    }
    params.validate().map_err(|e| e.to_string())?;
    Ok(SimulateArgs { json, cycles, params })
}
