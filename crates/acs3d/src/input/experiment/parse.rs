//! The experiment file as written: its TOML deserialised, nothing resolved or checked yet.

use std::fmt;

use acs3d_engine::colony::{BetaMode, Ends, GlobalRule, MeetRule, PheromoneStore};
use anyhow::Result;
use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use crate::input::registry::{FixedValues, GridTable};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ExperimentFile {
    pub(super) name: String,
    pub(super) scenarios: Vec<String>,
    pub(super) variants: Vec<VariantEntry>,
    pub(super) seeds: Seeds,
    pub(super) master_seed: Option<u64>,
    #[serde(default)]
    pub(super) params: FixedValues,
    /// The parameter axes and the departures (a scenario axis, docs/currents.md).
    #[serde(default)]
    pub(super) grid: GridTable,
    /// The turning columns in runs.csv (docs/tables.md); on anyway with a turn-limited scenario.
    pub(super) turning: Option<bool>,
}

#[derive(Debug)]
pub(super) enum Seeds {
    Count(u64),
    List(Vec<u64>),
}

/// A count or a list, with an error that says so (serde's untagged enums say only "data did not
/// match any variant of untagged enum Seeds").
impl<'de> Deserialize<'de> for Seeds {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct SeedsVisitor;
        impl<'de> Visitor<'de> for SeedsVisitor {
            type Value = Seeds;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a number of seeds (seeds = 10) or a list of seed indices (seeds = [0, 3, 7])",
                )
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Seeds, E> {
                Ok(Seeds::Count(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Seeds, E> {
                u64::try_from(v)
                    .map(Seeds::Count)
                    .map_err(|_| E::invalid_value(de::Unexpected::Signed(v), &self))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, seq: A) -> Result<Seeds, A::Error> {
                Vec::<u64>::deserialize(de::value::SeqAccessDeserializer::new(seq)).map(Seeds::List)
            }
        }
        deserializer.deserialize_any(SeedsVisitor)
    }
}

/// A variant entry: a preset name, or a table with switches (and an optional preset `base`).
#[derive(Debug)]
pub(super) enum VariantEntry {
    Preset(String),
    Custom(CustomVariant),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CustomVariant {
    pub(super) name: String,
    pub(super) base: Option<String>,
    pub(super) store: Option<PheromoneStore>,
    pub(super) beta: Option<BetaMode>,
    pub(super) global: Option<GlobalRule>,
    pub(super) ends: Option<Ends>,
    pub(super) meet: Option<MeetRule>,
    /// Run this variant only on these scenarios (names or sources as listed in `scenarios`).
    pub(super) scenarios: Option<Vec<String>>,
    /// The variant's own parameter values ([`crate::input::variant_params`]).
    #[serde(default)]
    pub(super) params: FixedValues,
}

impl<'de> Deserialize<'de> for VariantEntry {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct EntryVisitor;
        impl<'de> Visitor<'de> for EntryVisitor {
            type Value = VariantEntry;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a preset name or a table { name = ..., store = ..., beta = ..., global = ..., ends = ... }")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<VariantEntry, E> {
                Ok(VariantEntry::Preset(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<VariantEntry, A::Error> {
                CustomVariant::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(VariantEntry::Custom)
            }
        }
        deserializer.deserialize_any(EntryVisitor)
    }
}
