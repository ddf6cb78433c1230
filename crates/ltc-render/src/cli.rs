//! What the command-line tools share (feature `clap`): the flags of a random light set.

use crate::lights::{LightMix, LightType, PerType};

/// The random light set of a command-line tool, as flags: a count per light type
/// (`--lights`, `--spot-lights`, `--rect-lights`, `--disk-lights`, `--directional-lights`, from
/// the type table),
/// `--seed`, `--light-range` and `--hide-emitters`. Flatten it into a tool's `clap::Parser`.
///
/// ```
/// use clap::Parser;
/// use ltc_render::{cli::LightArgs, LightType};
/// #[derive(Parser)]
/// struct Tool {
///     #[command(flatten)]
///     lights: LightArgs,
/// }
/// let t = Tool::parse_from(["tool", "--spot-lights", "20", "--seed", "7"]);
/// assert_eq!((t.lights.counts[LightType::Point], t.lights.counts[LightType::Spot]), (100, 20));
/// assert_eq!(t.lights.seed, 7);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LightArgs {
    /// How many random lights of each type.
    pub counts: LightMix,
    /// The seed of the random lights.
    pub seed: u64,
    /// A range in metres for every light (the KHR_lights_punctual window); 0 keeps them
    /// unbounded, except in the clustered loop, where a range is derived from the intensity
    /// ([`crate::LightRange::from_metres`]).
    pub light_range: f32,
    /// Leave the area lights' own surfaces out of the frame ([`crate::FrameSettings::hide_emitters`]).
    pub hide_emitters: bool,
}

const SEED: &str = "seed";
const LIGHT_RANGE: &str = "light-range";
const HIDE_EMITTERS: &str = "hide-emitters";

impl clap::FromArgMatches for LightArgs {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let counts = PerType::from_fn(|t| m.get_one::<usize>(t.info().cli.0).copied().unwrap_or(0));
        Ok(Self {
            counts,
            seed: m.get_one::<u64>(SEED).copied().unwrap_or(1),
            light_range: m.get_one::<f32>(LIGHT_RANGE).copied().unwrap_or(0.0),
            hide_emitters: m.get_flag(HIDE_EMITTERS),
        })
    }

    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl clap::Args for LightArgs {
    fn augment_args(mut cmd: clap::Command) -> clap::Command {
        for t in LightType::ALL {
            let (flag, default, help) = t.info().cli;
            cmd = cmd.arg(
                clap::Arg::new(flag)
                    .long(flag)
                    .value_parser(clap::value_parser!(usize))
                    .default_value(default)
                    .help(format!("{help}.")),
            );
        }
        cmd.arg(
            clap::Arg::new(SEED)
                .long(SEED)
                .value_parser(clap::value_parser!(u64))
                .default_value("1")
                .help("Seed of the light set."),
        )
        .arg(
            clap::Arg::new(LIGHT_RANGE)
                .long(LIGHT_RANGE)
                .value_parser(clap::value_parser!(f32))
                .default_value("0")
                .allow_negative_numbers(true)
                .help(
                    "Give every light this range in metres (with the KHR_lights_punctual window); 0 keeps \
                     them unbounded, except in the clustered loop, where a range is derived from the \
                     intensity and an irradiance cut-off of 1e-3.",
                ),
        )
        .arg(clap::Arg::new(HIDE_EMITTERS).long(HIDE_EMITTERS).action(clap::ArgAction::SetTrue).help(
            "Leave the area lights' own surfaces out of the frame (drawn with their luminance by default).",
        ))
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl LightArgs {
    /// Names the count flags, for messages: `--lights, --spot-lights, --rect-lights,
    /// --disk-lights and --directional-lights`.
    pub fn count_flags() -> String {
        let flags: Vec<String> = LightType::ALL.iter().map(|t| format!("--{}", t.info().cli.0)).collect();
        match flags.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
            _ => flags.join(""),
        }
    }

    /// Returns the count flag of a light type, e.g. `--spot-lights`.
    pub fn count_flag(t: LightType) -> String {
        format!("--{}", t.info().cli.0)
    }
}
