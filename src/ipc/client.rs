//! The client: [`Lockstep`] over iceoryx2, one blocking request-reply per call.

use super::IpcError;
use super::service::{self, End, RequestResponse, ServiceNames, Services};
use super::wire::{
    CallId, ObservationReply, ResetRequest, RestoreRequest, STATUS_MALFORMED, STATUS_OK,
    STATUS_REJECTED, SnapshotReply, SnapshotRequest, StepRequest, WireObservation,
};
use crate::scene::Command;
use crate::sim::lockstep::{Advance, Lockstep};
use crate::sim::observation::Observation;
use iceoryx2::node::Node;
use iceoryx2::port::client::Client as RrClient;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use std::fmt::Debug;
use std::time::{Duration, Instant};

/// Longest sleep between checks while waiting for a reply.
const POLL: Duration = Duration::from_millis(100);
/// How often a waiting client checks that the server is still alive.
const LIVENESS_CHECK: Duration = Duration::from_secs(1);

type Port<Req, Resp> = RrClient<ipc::Service, Req, (), Resp, ()>;

/// A state saved in the server, named by its handle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Snapshot {
    handle: u64,
}

impl Snapshot {
    /// The server's handle of the saved state.
    pub fn handle(&self) -> u64 {
        self.handle
    }
}

/// A lockstep simulation in a `gelsim serve` process.
#[derive(Debug)]
pub struct Client {
    /// Owns the ports; kept for their lifetime.
    _node: Node<ipc::Service>,
    names: ServiceNames,
    services: Services,
    step: Port<StepRequest, ObservationReply>,
    reset: Port<ResetRequest, ObservationReply>,
    snapshot: Port<SnapshotRequest, SnapshotReply>,
    restore: Port<RestoreRequest, ObservationReply>,
    requested: Notifier<ipc::Service>,
    replies: Listener<ipc::Service>,
    rejected_commands: u64,
    /// Call id of the last request: seeded per client (process id, start time), then +1.
    next_call_id: u64,
}

fn port<Req: Debug + ZeroCopySend, Resp: Debug + ZeroCopySend>(
    factory: &RequestResponse<Req, Resp>,
) -> Result<Port<Req, Resp>, IpcError> {
    factory
        .client_builder()
        .create()
        .map_err(|e| IpcError::Setup(format!("client port: {e}")))
}

impl Client {
    /// Connect to the server of `<prefix>/<namespace>`, waiting up to `timeout` for it.
    pub fn connect(prefix: &str, namespace: &str, timeout: Duration) -> Result<Self, IpcError> {
        let names = ServiceNames::new(prefix, namespace)?;
        // The planner keeps its own signal handling.
        let node = service::node(&names, End::Client, SignalHandlingMode::Disabled)?;
        let start = Instant::now();
        let services = loop {
            let error = match Services::open(&node, &names, End::Client) {
                Ok(s) if s.step.dynamic_config().number_of_servers() > 0 => break s,
                Ok(_) => "its services exist but no server is attached".to_string(),
                Err(e) => e.to_string(),
            };
            if start.elapsed() >= timeout {
                return Err(IpcError::NoServer {
                    names: names.root().to_string(),
                    waited_s: start.elapsed().as_secs_f64(),
                    detail: error,
                });
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        Ok(Client {
            step: port(&services.step)?,
            reset: port(&services.reset)?,
            snapshot: port(&services.snapshot)?,
            restore: port(&services.restore)?,
            requested: Services::notifier(&services.requests)?,
            replies: Services::listener(&services.replies)?,
            _node: node,
            names,
            services,
            rejected_commands: 0,
            next_call_id: first_call_id(),
        })
    }

    /// Commands the server has rejected since it started (all clients), as of the last
    /// reply.
    pub fn server_rejections(&self) -> u64 {
        self.rejected_commands
    }

    /// Subscribe to the `state` stream (the observation after every call of any client;
    /// starts with the latest one).
    pub fn subscribe_state(&self) -> Result<StateStream, IpcError> {
        let subscriber = self
            .services
            .state
            .subscriber_builder()
            .create()
            .map_err(|e| {
                IpcError::Setup(format!("subscriber of {}: {e}", self.names.of("state")))
            })?;
        Ok(StateStream { subscriber })
    }

    /// A fresh call id.
    fn call_id(&mut self) -> u64 {
        self.next_call_id = self.next_call_id.wrapping_add(1);
        self.next_call_id
    }

    /// Send `request` on `port` and wait for its reply (as long as the server lives);
    /// replies with another call id are dropped.
    fn call<Req, Resp>(&self, port: &Port<Req, Resp>, request: Req) -> Result<Resp, IpcError>
    where
        Req: Debug + ZeroCopySend + CallId + Copy,
        Resp: Debug + ZeroCopySend + CallId + Copy,
    {
        let transport = |e: &dyn std::fmt::Display| IpcError::Transport(e.to_string());
        let gone = || IpcError::ServerGone(self.names.root().to_string());
        let call_id = request.call_id();
        let send = || -> Result<_, IpcError> {
            let pending = port.send_copy(request).map_err(|e| transport(&e))?;
            if pending.number_of_server_connections() == 0 {
                return Err(gone());
            }
            self.requested.notify().map_err(|e| transport(&e))?;
            Ok(pending)
        };
        let mut pending = send()?;
        let mut sent = Instant::now();
        let mut checked = sent;
        loop {
            let receive = || -> Result<Option<Resp>, IpcError> {
                while let Some(reply) = pending.receive().map_err(|e| transport(&e))? {
                    if reply.payload().call_id() == call_id {
                        return Ok(Some(*reply.payload()));
                    }
                }
                Ok(None)
            };
            // The reply of a short call comes sooner than a sleeping client would wake.
            if let Some(reply) = service::poll_briefly(sent, || receive().transpose()) {
                return reply;
            }
            if !pending.is_connected() {
                // The reply may have come just before the server let the request go.
                if let Some(reply) = receive()? {
                    return Ok(reply);
                }
                // Let go without a reply: a dead client's request, finished late, closed
                // this client's reused channel (iceoryx2 0.10, issue #1905). Send the call
                // again; if it ran after all, the server answers from its recent replies.
                drop(pending);
                pending = send()?;
                sent = Instant::now();
            }
            // Returns at the next reply event (any client's) or after POLL.
            self.replies
                .timed_wait(|_| {}, POLL)
                .map_err(|e| transport(&e))?;
            if checked.elapsed() >= LIVENESS_CHECK {
                checked = Instant::now();
                // A crashed server's port stays registered until its node is cleaned up.
                if !service::server_alive(&self.names) {
                    return Err(gone());
                }
            }
        }
    }

    /// The observation of `reply`, or its failure.
    fn observation(&mut self, reply: &ObservationReply) -> Result<Observation, IpcError> {
        self.rejected_commands = reply.rejected_commands;
        let message = || {
            reply
                .message
                .to_str("message")
                .unwrap_or("(unreadable message)")
                .to_string()
        };
        match reply.status {
            STATUS_OK => Ok(reply.observation.decode()?),
            STATUS_REJECTED => Err(IpcError::Rejected {
                index: reply.command_index as usize,
                reason: message(),
            }),
            STATUS_MALFORMED => Err(IpcError::Malformed(message())),
            _ => Err(IpcError::Failed(message())),
        }
    }
}

/// A call-id seed unlikely to repeat in another client: process id and start time, ns.
fn first_call_id() -> u64 {
    let now_ns = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    (u64::from(std::process::id()) << 40) ^ now_ns
}

impl Lockstep for Client {
    type Snapshot = Snapshot;
    type Error = IpcError;

    fn step(&mut self, commands: &[Command], advance: Advance) -> Result<Observation, IpcError> {
        let mut request = StepRequest::new(commands, advance)?;
        request.set_call_id(self.call_id());
        let reply = self.call(&self.step, request)?;
        self.observation(&reply)
    }

    fn reset(&mut self) -> Result<Observation, IpcError> {
        let request = ResetRequest {
            call_id: self.call_id(),
        };
        let reply = self.call(&self.reset, request)?;
        self.observation(&reply)
    }

    fn snapshot(&mut self) -> Result<Snapshot, IpcError> {
        let request = SnapshotRequest {
            call_id: self.call_id(),
        };
        let reply = self.call(&self.snapshot, request)?;
        match reply.status {
            STATUS_OK => Ok(Snapshot {
                handle: reply.handle,
            }),
            _ => Err(IpcError::Failed(
                reply.message.to_str("message")?.to_string(),
            )),
        }
    }

    fn restore(&mut self, snapshot: &Snapshot) -> Result<Observation, IpcError> {
        let request = RestoreRequest {
            call_id: self.call_id(),
            handle: snapshot.handle,
        };
        let reply = self.call(&self.restore, request)?;
        self.observation(&reply)
    }
}

/// The `state` stream of a server.
#[derive(Debug)]
pub struct StateStream {
    subscriber: Subscriber<ipc::Service, WireObservation, ()>,
}

impl StateStream {
    /// The next observation published, if one is waiting.
    pub fn try_next(&self) -> Result<Option<Observation>, IpcError> {
        match self.subscriber.receive() {
            Ok(Some(sample)) => Ok(Some(sample.payload().decode()?)),
            Ok(None) => Ok(None),
            Err(e) => Err(IpcError::Transport(e.to_string())),
        }
    }
}
