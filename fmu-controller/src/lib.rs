//! `SyncController`: the paper's synchronizing state feedback. The law is in [`law`].

pub mod law;
