//! The iceoryx2 services of one robot, named `<prefix>/<namespace>/<service>`, with the
//! settings both ends must agree on; the server creates them, clients open them.

use super::IpcError;
use super::wire::{
    ObservationReply, ResetRequest, RestoreRequest, SnapshotReply, SnapshotRequest, StepRequest,
    WireObservation,
};
use iceoryx2::config::Config;
use iceoryx2::node::{Node, NodeState, NodeView};
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::{event, publish_subscribe, request_response};
use std::fmt::{Debug, Display};
use std::time::{Duration, Instant};

/// Clients one server accepts at once.
pub const MAX_CLIENTS: usize = 16;

/// How long a client waiting for its reply, and a server that has just answered, poll
/// before they sleep on an event. Waking a sleeping process costs about 100 µs on an idle
/// virtual machine (`cargo bench --bench ipc_latency`: a Steps(0) round trip of ≈ 110 µs
/// idle, ≈ 35 µs with a core kept busy), more than a strip's mechanics step (≈ 60 µs), so
/// a lockstep loop of short calls polls through its partner's turn; a long call costs at
/// most this much CPU a side before sleeping.
pub const POLL_BEFORE_SLEEP: Duration = Duration::from_micros(200);

/// Call `ready` until it yields something or [`POLL_BEFORE_SLEEP`] has passed since
/// `since` (at least once either way).
pub fn poll_briefly<T>(since: Instant, mut ready: impl FnMut() -> Option<T>) -> Option<T> {
    loop {
        if let Some(value) = ready() {
            return Some(value);
        }
        if since.elapsed() >= POLL_BEFORE_SLEEP {
            return None;
        }
        std::hint::spin_loop();
    }
}

/// A request-response service of this adapter.
pub(super) type RequestResponse<Req, Resp> =
    request_response::PortFactory<ipc::Service, Req, (), Resp, ()>;

/// Which end opens the services.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum End {
    /// Creates them (or opens them if clients still hold them).
    Server,
    /// Opens them; they must exist.
    Client,
}

// iceoryx2 0.10 cleans up every dead node on node creation by default. A client that died
// mid-request must not be cleaned while the server still holds its request: a new client
// would reuse its channel and lose its reply (iceoryx2 issue #1905). So gelsim nodes clean
// up only the dead nodes of their own names, and only the server does, when idle.
fn config() -> Config {
    let mut config = Config::global_config().clone();
    config.global.node.cleanup_dead_nodes_on_creation = false;
    config.global.node.cleanup_dead_nodes_on_destruction = false;
    config
}

fn node_name(names: &ServiceNames, end: End) -> String {
    let end = match end {
        End::Server => "server",
        End::Client => "client",
    };
    format!("gelsim-{end} {}", names.root())
}

/// A node for one end of `names`' services (named after both). `signals`: whether
/// iceoryx2 takes SIGINT and SIGTERM (`gelsim serve`) or leaves them to the host program
/// (a planner's client, the ROS 2 node).
pub(super) fn node(
    names: &ServiceNames,
    end: End,
    signals: SignalHandlingMode,
) -> Result<Node<ipc::Service>, IpcError> {
    let name = node_name(names, end);
    let name = NodeName::new(&name)
        .map_err(|e| IpcError::Setup(format!("node name {name:?} is not valid: {e}")))?;
    NodeBuilder::new()
        .name(&name)
        .config(&config())
        .signal_handling_mode(signals)
        .create::<ipc::Service>()
        .map_err(|e| IpcError::Setup(format!("iceoryx2 node: {e}")))
}

/// Calls `f` with the state of every node of `names`' services, either end.
fn for_each_node(names: &ServiceNames, mut f: impl FnMut(NodeState<ipc::Service>)) {
    let ours = [End::Server, End::Client].map(|end| node_name(names, end));
    let of_ours = |details: &Option<iceoryx2::node::NodeDetails>| {
        details
            .as_ref()
            .is_some_and(|d| ours.iter().any(|n| n == d.name().as_str()))
    };
    // A failed listing only delays the cleanup or the liveness check to the next call.
    let _ = Node::<ipc::Service>::list(&config(), |state| {
        let mine = match &state {
            NodeState::Alive(view) => of_ours(view.details()),
            NodeState::Dead(view) => of_ours(view.details()),
            NodeState::Inaccessible(_) | NodeState::Undefined(_) => false,
        };
        if mine {
            f(state);
        }
        CallbackProgression::Continue
    });
}

/// Remove the stale resources of the dead nodes of `names` (crashed servers and clients);
/// returns how many were removed.
pub(super) fn remove_dead_nodes(names: &ServiceNames) -> u64 {
    let mut removed = 0;
    for_each_node(names, |state| {
        if let NodeState::Dead(view) = state
            && view.try_remove_stale_resources().is_ok()
        {
            removed += 1;
        }
    });
    removed
}

/// Whether a server node of `names` is alive.
pub(super) fn server_alive(names: &ServiceNames) -> bool {
    let server = node_name(names, End::Server);
    let mut alive = false;
    for_each_node(names, |state| {
        if let NodeState::Alive(view) = state {
            alive |= view
                .details()
                .as_ref()
                .is_some_and(|d| d.name().as_str() == server);
        }
    });
    alive
}

/// Full service names of one robot: `<prefix>/<namespace>/step` etc.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServiceNames {
    root: String,
}

impl ServiceNames {
    /// Names under `<prefix>/<namespace>` (slashes at either end of each part are dropped).
    pub fn new(prefix: &str, namespace: &str) -> Result<Self, IpcError> {
        let parts = [prefix, namespace].map(|p| p.trim_matches('/'));
        if let Some(empty) = ["prefix", "namespace"]
            .iter()
            .zip(parts)
            .find(|(_, p)| p.is_empty())
        {
            return Err(IpcError::Setup(format!(
                "{} is empty: give a name such as `gelsim`",
                empty.0
            )));
        }
        Ok(ServiceNames {
            root: parts.join("/"),
        })
    }

    /// `<prefix>/<namespace>`.
    pub fn root(&self) -> &str {
        &self.root
    }

    /// Full name of `service` (e.g. `step`).
    pub fn of(&self, service: &str) -> String {
        format!("{}/{service}", self.root)
    }

    fn service_name(&self, service: &str) -> Result<ServiceName, IpcError> {
        let full = self.of(service);
        ServiceName::new(&full)
            .map_err(|e| IpcError::Setup(format!("service name {full:?} is not valid: {e}")))
    }
}

fn setup<E: Display>(what: String) -> impl FnOnce(E) -> IpcError {
    move |e| IpcError::Setup(format!("{what}: {e}"))
}

fn request_response<Req, Resp>(
    node: &Node<ipc::Service>,
    names: &ServiceNames,
    service: &str,
    end: End,
) -> Result<RequestResponse<Req, Resp>, IpcError>
where
    Req: Debug + ZeroCopySend,
    Resp: Debug + ZeroCopySend,
{
    let builder = node
        .service_builder(&names.service_name(service)?)
        .request_response::<Req, Resp>()
        .max_servers(1)
        .max_clients(MAX_CLIENTS)
        .max_nodes(MAX_CLIENTS + 1)
        .max_active_requests_per_client(1)
        .max_response_buffer_size(1)
        .enable_fire_and_forget_requests(false);
    let what = format!("service {}", names.of(service));
    match end {
        End::Server => builder.open_or_create().map_err(setup(what)),
        End::Client => builder.open().map_err(setup(what)),
    }
}

fn event(
    node: &Node<ipc::Service>,
    names: &ServiceNames,
    service: &str,
    end: End,
) -> Result<event::PortFactory<ipc::Service>, IpcError> {
    let builder = node
        .service_builder(&names.service_name(service)?)
        .event()
        .max_nodes(MAX_CLIENTS + 1)
        .max_notifiers(MAX_CLIENTS + 1)
        .max_listeners(MAX_CLIENTS + 1);
    let what = format!("service {}", names.of(service));
    match end {
        End::Server => builder.open_or_create().map_err(setup(what)),
        End::Client => builder.open().map_err(setup(what)),
    }
}

/// The services of one robot.
#[derive(Debug)]
pub(super) struct Services {
    pub step: RequestResponse<StepRequest, ObservationReply>,
    pub reset: RequestResponse<ResetRequest, ObservationReply>,
    pub snapshot: RequestResponse<SnapshotRequest, SnapshotReply>,
    pub restore: RequestResponse<RestoreRequest, ObservationReply>,
    /// Observation after every call that changed the state.
    pub state: publish_subscribe::PortFactory<ipc::Service, WireObservation, ()>,
    /// Clients notify after each request (wakes the server).
    pub requests: event::PortFactory<ipc::Service>,
    /// The server notifies after each reply (wakes waiting clients).
    pub replies: event::PortFactory<ipc::Service>,
}

impl Services {
    /// Open (or, for the server, create) every service of `names`.
    pub fn open(
        node: &Node<ipc::Service>,
        names: &ServiceNames,
        end: End,
    ) -> Result<Self, IpcError> {
        let state = node
            .service_builder(&names.service_name("state")?)
            .publish_subscribe::<WireObservation>()
            .max_publishers(1)
            .max_subscribers(MAX_CLIENTS)
            .max_nodes(MAX_CLIENTS + 1)
            .history_size(1)
            .subscriber_max_buffer_size(16);
        let what = format!("service {}", names.of("state"));
        let state = match end {
            End::Server => state.open_or_create().map_err(setup(what))?,
            End::Client => state.open().map_err(setup(what))?,
        };
        Ok(Services {
            step: request_response(node, names, "step", end)?,
            reset: request_response(node, names, "reset", end)?,
            snapshot: request_response(node, names, "snapshot", end)?,
            restore: request_response(node, names, "restore", end)?,
            state,
            requests: event(node, names, "request_event", end)?,
            replies: event(node, names, "reply_event", end)?,
        })
    }

    /// A notifier on `factory`.
    pub fn notifier(
        factory: &event::PortFactory<ipc::Service>,
    ) -> Result<Notifier<ipc::Service>, IpcError> {
        factory
            .notifier_builder()
            .create()
            .map_err(setup("event notifier".into()))
    }

    /// A listener on `factory`.
    pub fn listener(
        factory: &event::PortFactory<ipc::Service>,
    ) -> Result<Listener<ipc::Service>, IpcError> {
        factory
            .listener_builder()
            .create()
            .map_err(setup("event listener".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polling_stops_at_the_first_value_or_after_its_window() {
        let mut calls = 0;
        let third = poll_briefly(Instant::now(), || {
            calls += 1;
            (calls == 3).then_some(calls)
        });
        assert_eq!(third, Some(3));
        let start = Instant::now();
        assert_eq!(poll_briefly(start, || None::<()>), None);
        assert!(start.elapsed() >= POLL_BEFORE_SLEEP);
        // Past its window already, it still looks once.
        let mut looked = false;
        let late = Instant::now() - 2 * POLL_BEFORE_SLEEP;
        assert_eq!(
            poll_briefly(late, || {
                looked = true;
                Some(())
            }),
            Some(())
        );
        assert!(looked);
    }
}
