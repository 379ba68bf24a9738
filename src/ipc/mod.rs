//! iceoryx2 adapter: lockstep services of one robot in a server process, and the client
//! planners drive them with (DESIGN §2: depends on `sim`, never the reverse).
//!
//! `gelsim serve SCENE` runs a [`Server`] around a [`LocalSim`](crate::sim::lockstep::LocalSim);
//! `gelsim node SCENE --ipc` serves the same services from the ROS 2 node through the same
//! [`Endpoint`] (stepped by clients with `--rate lockstep`);
//! a [`Client`] implements the same [`Lockstep`](crate::sim::lockstep::Lockstep) trait, so
//! a planner written against the trait runs in-process or over shared memory unchanged, with
//! bit-identical observations. Services, under `<prefix>/<namespace>/`:
//!
//! | service | pattern | payloads ([`wire`]) |
//! | --- | --- | --- |
//! | `step` | request-response | [`wire::StepRequest`] → [`wire::ObservationReply`] |
//! | `reset` | request-response | [`wire::ResetRequest`] → [`wire::ObservationReply`] |
//! | `snapshot` | request-response | [`wire::SnapshotRequest`] → [`wire::SnapshotReply`] |
//! | `restore` | request-response | [`wire::RestoreRequest`] → [`wire::ObservationReply`] |
//! | `state` | publish-subscribe | [`wire::WireObservation`] after every call |
//! | `request_event`, `reply_event` | event | wake the server / the waiting clients |
//!
//! Snapshots stay in the server: a [`Snapshot`] is a handle (u64) to a state the server
//! keeps (the newest `max_snapshots`, see `gelsim serve --max-snapshots`).
//!
//! ```no_run
//! use gelsim::ipc::Client;
//! use gelsim::scene::{Command, Light};
//! use gelsim::sim::lockstep::{Advance, Lockstep};
//! use std::time::Duration;
//!
//! # fn main() -> Result<(), gelsim::ipc::IpcError> {
//! // `gelsim serve launch_configs/strip_lit.yaml` serves gelsim/strip_lit/...
//! let mut sim = Client::connect("gelsim", "strip_lit", Duration::from_secs(10))?;
//! let start = sim.snapshot()?;
//! let light = Command::Light(Light::new("top", [0.0, 0.0, -1.0], 960.0, None));
//! let lit = sim.step(&[light], Advance::Duration(1.0))?;
//! sim.restore(&start)?;
//! let dark = sim.step(&[], Advance::Duration(1.0))?;
//! println!("leg span lit {} m, dark {} m", lit.leg_span_m, dark.leg_span_m);
//! # Ok(())
//! # }
//! ```

mod client;
mod server;
mod service;
pub mod wire;

pub use client::{Client, Snapshot, StateStream};
pub use server::{Endpoint, ServeError, Served, Server};
pub use service::{MAX_CLIENTS, ServiceNames};

/// Why an IPC call or the server failed.
#[derive(Debug, thiserror::Error)]
pub enum IpcError {
    /// iceoryx2 could not set up a node, service or port.
    #[error("{0}")]
    Setup(String),
    /// Another live server serves these names.
    #[error(
        "another gelsim server is already serving {0}; stop it or choose another prefix \
         (serve --prefix, node --ipc-prefix) or --namespace"
    )]
    AlreadyServed(String),
    /// No server answered in time.
    #[error("no gelsim server serves {names} (waited {waited_s} s): {detail}")]
    NoServer {
        /// `<prefix>/<namespace>`.
        names: String,
        /// How long the client waited, s.
        waited_s: f64,
        /// The last failure.
        detail: String,
    },
    /// The server went away during a call.
    #[error("the gelsim server of {0} went away during the call")]
    ServerGone(String),
    /// Sending or receiving failed.
    #[error("{0}")]
    Transport(String),
    /// A command or observation does not fit the wire form, or a reply was malformed.
    #[error(transparent)]
    Wire(#[from] wire::WireError),
    /// Command `index` was rejected (as `LockstepError::Command`: the commands before it
    /// were applied and no step was taken).
    #[error("command {index} rejected: {reason}")]
    Rejected {
        /// Position of the rejected command in the call.
        index: usize,
        /// Why (the simulation's message: field and allowed range).
        reason: String,
    },
    /// The server could not decode the request (nothing was applied).
    #[error("request malformed: {0}")]
    Malformed(String),
    /// The simulation cannot go on, or the snapshot is unknown.
    #[error("{0}")]
    Failed(String),
}
