//! The TOML file schemas and their readers: experiment files for `poroslide run`
//! ([`experiment`]) and campaign files for `poroslide fit campaign` ([`campaign`]).
//! Each deserializes into library types (`Protocol`, `CampaignRun`, ...) with
//! errors naming the file, line and key.

pub mod campaign;
pub mod experiment;
