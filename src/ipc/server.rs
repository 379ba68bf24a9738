//! The lockstep server: answers `step`, `reset`, `snapshot` and `restore` requests by
//! driving one [`LocalSim`], publishes every resulting observation on `state`, and advances
//! only when asked.

use super::IpcError;
use super::service::{self, End, RequestResponse, ServiceNames, Services};
use super::wire::{
    CallId, Message, ObservationReply, ResetRequest, RestoreRequest, STATUS_FAILED,
    STATUS_MALFORMED, STATUS_OK, STATUS_REJECTED, SnapshotReply, SnapshotRequest, StepRequest,
    WireObservation,
};
use crate::sim::lockstep::{LocalSim, Lockstep, LockstepError, Snapshot};
use crate::sim::observation::Observation;
use iceoryx2::node::Node;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::{Publisher, PublisherCreateError};
use iceoryx2::port::server::Server as RrServer;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::server::ServerCreateError;
use std::collections::VecDeque;
use std::fmt::Debug;
use std::time::Duration;

/// How often the server looks for requests without a wake-up and removes the resources
/// of dead nodes (crashed clients).
const TICK: Duration = Duration::from_millis(250);

type Port<Req, Resp> = RrServer<ipc::Service, Req, (), Resp, ()>;

/// A lockstep server of one robot.
#[derive(Debug)]
pub struct Server {
    /// Wakes the loop when a client has sent a request.
    requests: Listener<ipc::Service>,
    core: Core,
}

/// Everything the request handlers change.
#[derive(Debug)]
struct Core {
    /// Owns the ports; kept for their lifetime.
    _node: Node<ipc::Service>,
    names: ServiceNames,
    step: Port<StepRequest, ObservationReply>,
    reset: Port<ResetRequest, ObservationReply>,
    snapshot: Port<SnapshotRequest, SnapshotReply>,
    restore: Port<RestoreRequest, ObservationReply>,
    replied: Notifier<ipc::Service>,
    /// Replies to the latest calls, for clients that send a call again.
    recent_observations: Recent<ObservationReply>,
    recent_snapshots: Recent<SnapshotReply>,
    robot: Robot,
    /// Dead nodes whose resources were removed at start.
    cleaned_at_start: u64,
}

/// The simulation and what the server keeps about it.
#[derive(Debug)]
struct Robot {
    sim: LocalSim,
    state: Publisher<ipc::Service, WireObservation, ()>,
    snapshots: VecDeque<(u64, Snapshot)>,
    max_snapshots: usize,
    next_handle: u64,
    rejected_commands: u64,
}

/// Calls remembered per reply type.
const RECENT_CALLS: usize = 8;

/// The replies to the latest `RECENT_CALLS` calls, by call id. A client sends a call again
/// when iceoryx2 dropped it (see `Client::call`); if it was executed after all, the repeat
/// gets the same reply instead of running twice.
#[derive(Debug)]
struct Recent<R>(VecDeque<(u64, R)>);

impl<R: Copy> Recent<R> {
    fn get(&self, call_id: u64) -> Option<R> {
        self.0
            .iter()
            .find(|(id, _)| *id == call_id)
            .map(|(_, r)| *r)
    }

    fn put(&mut self, call_id: u64, reply: R) {
        if self.0.len() == RECENT_CALLS {
            self.0.pop_front();
        }
        self.0.push_back((call_id, reply));
    }
}

fn port<Req: Debug + ZeroCopySend, Resp: Debug + ZeroCopySend>(
    factory: &RequestResponse<Req, Resp>,
    names: &ServiceNames,
    service: &str,
) -> Result<Port<Req, Resp>, IpcError> {
    factory.server_builder().create().map_err(|e| match e {
        ServerCreateError::ExceedsMaxSupportedServers => {
            IpcError::AlreadyServed(names.root().to_string())
        }
        e => IpcError::Setup(format!("server port of {}: {e}", names.of(service))),
    })
}

fn publisher(
    services: &Services,
    names: &ServiceNames,
) -> Result<Publisher<ipc::Service, WireObservation, ()>, IpcError> {
    services
        .state
        .publisher_builder()
        .create()
        .map_err(|e| match e {
            PublisherCreateError::ExceedsMaxSupportedPublishers => {
                IpcError::AlreadyServed(names.root().to_string())
            }
            e => IpcError::Setup(format!("publisher of {}: {e}", names.of("state"))),
        })
}

impl Server {
    /// Serve `sim` under `names`, keeping at most `max_snapshots` snapshots (≥ 1).
    ///
    /// First removes the stale resources of dead nodes of these names (e.g. a SIGKILLed
    /// server). Fails if another live server serves `names`, or if the robot does not fit
    /// the wire form ([`super::wire::MAX_PIECES`], [`super::wire::MAX_LIMBS`]).
    pub fn start(
        sim: LocalSim,
        names: ServiceNames,
        max_snapshots: usize,
    ) -> Result<Self, IpcError> {
        if max_snapshots == 0 {
            return Err(IpcError::Setup(
                "max_snapshots = 0: must be at least 1".to_string(),
            ));
        }
        WireObservation::new(&sim.simulation().observe()).map_err(|e| {
            IpcError::Setup(format!("this robot does not fit an IPC observation: {e}"))
        })?;
        let node = service::node(&names, End::Server)?;
        let cleaned = service::remove_dead_nodes(&names);
        let services = Services::open(&node, &names, End::Server)?;
        let core = Core {
            step: port(&services.step, &names, "step")?,
            reset: port(&services.reset, &names, "reset")?,
            snapshot: port(&services.snapshot, &names, "snapshot")?,
            restore: port(&services.restore, &names, "restore")?,
            replied: Services::notifier(&services.replies)?,
            recent_observations: Recent(VecDeque::new()),
            recent_snapshots: Recent(VecDeque::new()),
            robot: Robot {
                sim,
                state: publisher(&services, &names)?,
                snapshots: VecDeque::new(),
                max_snapshots,
                next_handle: 1,
                rejected_commands: 0,
            },
            _node: node,
            names,
            cleaned_at_start: cleaned,
        };
        Ok(Server {
            requests: Services::listener(&services.requests)?,
            core,
        })
    }

    /// Dead nodes whose stale resources were removed at start.
    pub fn cleaned_dead_nodes(&self) -> u64 {
        self.core.cleaned_at_start
    }

    /// `<prefix>/<namespace>` served.
    pub fn names(&self) -> &ServiceNames {
        &self.core.names
    }

    /// Answer requests until SIGINT or SIGTERM. A client that dies mid-request only loses
    /// its reply; a bad request gets a reply saying why; either way the server goes on.
    pub fn run(&mut self) -> Result<(), IpcError> {
        let Server { requests, core } = self;
        let failed = |e: &dyn std::fmt::Display| IpcError::Setup(format!("waitset: {e}"));
        let waitset = WaitSetBuilder::new()
            .create::<ipc::Service>()
            .map_err(|e| failed(&e))?;
        let woken = waitset
            .attach_notification(requests)
            .map_err(|e| failed(&e))?;
        let tick = waitset.attach_interval(TICK).map_err(|e| failed(&e))?;
        waitset
            .wait_and_process(|id| {
                if id.has_event_from(&woken) {
                    // Drain the notifications, or the waitset wakes again at once.
                    if let Err(e) = requests.try_wait(|_| {}) {
                        eprintln!("gelsim serve: reading request events: {e}");
                    }
                    core.answer_all();
                }
                if id.has_event_from(&tick) {
                    // A request whose wake-up was missed waits at most one tick.
                    core.answer_all();
                    // Idle here: no request of a dead client is held (see service::config).
                    let cleaned = service::remove_dead_nodes(&core.names);
                    if cleaned > 0 {
                        eprintln!("gelsim serve: removed the resources of {cleaned} dead node(s)");
                    }
                }
                CallbackProgression::Continue
            })
            .map(|_| ())
            .map_err(|e| failed(&e))
    }
}

impl Core {
    /// Answer every waiting request (step first, then reset, restore, snapshot).
    fn answer_all(&mut self) {
        let mut answered = false;
        loop {
            let mut any = false;
            let (robot, observations) = (&mut self.robot, &mut self.recent_observations);
            any |= answer(&self.step.receive(), "step", observations, |r| {
                robot.on_step(r)
            });
            any |= answer(&self.reset.receive(), "reset", observations, |_| {
                robot.on_reset()
            });
            any |= answer(&self.restore.receive(), "restore", observations, |r| {
                robot.on_restore(r)
            });
            any |= answer(
                &self.snapshot.receive(),
                "snapshot",
                &mut self.recent_snapshots,
                |_| robot.on_snapshot(),
            );
            if !any {
                break;
            }
            answered = true;
        }
        if answered && let Err(e) = self.replied.notify() {
            eprintln!("gelsim serve: notifying clients: {e}");
        }
    }
}

impl Robot {
    fn on_step(&mut self, request: &StepRequest) -> ObservationReply {
        match request.decode() {
            Ok((commands, advance)) => {
                let result = self.sim.step(&commands, advance);
                self.reply(result)
            }
            Err(e) => {
                self.rejected_commands += 1;
                eprintln!("gelsim serve: step: malformed request: {e}");
                self.failure(STATUS_MALFORMED, 0, &e.to_string())
            }
        }
    }

    fn on_reset(&mut self) -> ObservationReply {
        let result = self.sim.reset();
        self.reply(result)
    }

    fn on_snapshot(&mut self) -> SnapshotReply {
        let result = self.sim.snapshot();
        match result {
            Ok(snapshot) => {
                let handle = self.next_handle;
                self.next_handle += 1;
                if self.snapshots.len() == self.max_snapshots {
                    self.snapshots.pop_front();
                }
                self.snapshots.push_back((handle, snapshot));
                SnapshotReply {
                    call_id: 0,
                    status: STATUS_OK,
                    handle,
                    message: Message::default(),
                }
            }
            Err(e) => SnapshotReply {
                call_id: 0,
                status: STATUS_FAILED,
                handle: 0,
                message: Message::truncated(&e.to_string()),
            },
        }
    }

    fn on_restore(&mut self, request: &RestoreRequest) -> ObservationReply {
        let Some((_, snapshot)) = self.snapshots.iter().find(|(h, _)| *h == request.handle) else {
            let message = format!(
                "snapshot {} is unknown to this server: handles come from its snapshot \
                 replies, and it keeps the newest {}",
                request.handle, self.max_snapshots
            );
            return self.failure(STATUS_FAILED, 0, &message);
        };
        let result = self.sim.restore(snapshot);
        self.reply(result)
    }

    /// The reply for `result`; publishes the observation on `state` when it succeeded.
    fn reply(&mut self, result: Result<Observation, LockstepError>) -> ObservationReply {
        match result {
            Ok(obs) => {
                let observation = wire_observation(&obs);
                if let Err(e) = self.state.send_copy(observation) {
                    eprintln!("gelsim serve: publishing state: {e}");
                }
                ObservationReply {
                    call_id: 0,
                    status: STATUS_OK,
                    command_index: 0,
                    rejected_commands: self.rejected_commands,
                    message: Message::default(),
                    observation,
                }
            }
            Err(LockstepError::Command { index, source }) => {
                self.rejected_commands += 1;
                eprintln!("gelsim serve: step: command {index} rejected: {source}");
                self.failure(STATUS_REJECTED, index as u32, &source.to_string())
            }
            Err(e @ LockstepError::Sim(_)) => {
                eprintln!("gelsim serve: {e}");
                self.failure(STATUS_FAILED, 0, &e.to_string())
            }
        }
    }

    /// A failure reply carrying the present observation.
    fn failure(&self, status: u32, command_index: u32, message: &str) -> ObservationReply {
        ObservationReply {
            call_id: 0,
            status,
            command_index,
            rejected_commands: self.rejected_commands,
            message: Message::truncated(message),
            observation: wire_observation(&self.sim.simulation().observe()),
        }
    }
}

fn wire_observation(obs: &Observation) -> WireObservation {
    WireObservation::new(obs).expect("Server::start checked that the robot fits the wire")
}

/// What `Server::receive` returns.
type Received<Req, Resp, E> =
    Result<Option<iceoryx2::active_request::ActiveRequest<ipc::Service, Req, (), Resp, ()>>, E>;

/// Answer the request in `received` (if any) with `handle`, or with the recent reply to
/// the same call; true if there was a request.
fn answer<Req, Resp, E>(
    received: &Received<Req, Resp, E>,
    service: &str,
    recent: &mut Recent<Resp>,
    handle: impl FnOnce(&Req) -> Resp,
) -> bool
where
    Req: Debug + ZeroCopySend + CallId,
    Resp: Debug + ZeroCopySend + CallId + Copy,
    E: std::fmt::Display,
{
    match received {
        Ok(Some(request)) => {
            let call_id = request.payload().call_id();
            let response = recent.get(call_id).unwrap_or_else(|| {
                let mut response = handle(request.payload());
                response.set_call_id(call_id);
                recent.put(call_id, response);
                response
            });
            if let Err(e) = request.send_copy(response) {
                eprintln!("gelsim serve: {service}: reply not delivered (client gone?): {e}");
            }
            true
        }
        Ok(None) => false,
        Err(e) => {
            eprintln!("gelsim serve: {service}: receiving: {e}");
            false
        }
    }
}
