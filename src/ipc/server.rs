//! Answering a robot's `step`, `reset`, `snapshot` and `restore` requests and publishing
//! its `state` stream. An [`Endpoint`] holds the services and answers whatever waits when
//! its host polls it, by calling a [`Served`] simulation; two hosts share it: the lockstep
//! [`Server`] of `gelsim serve` (a [`LocalSim`], woken by its own wait set) and the ROS 2
//! node (`gelsim node --ipc`, polled from the node's loop).

use super::IpcError;
use super::service::{self, End, RequestResponse, ServiceNames, Services};
use super::wire::{
    CallId, Message, ObservationReply, ResetRequest, RestoreRequest, STATUS_FAILED,
    STATUS_MALFORMED, STATUS_OK, STATUS_REJECTED, SnapshotReply, SnapshotRequest, StepRequest,
    WireObservation,
};
use crate::scene::Command;
use crate::sim::lockstep::{Advance, LocalSim, Lockstep, LockstepError, Snapshot};
use crate::sim::observation::Observation;
use iceoryx2::node::Node;
use iceoryx2::port::listener::{Listener, ListenerWaitError};
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::{Publisher, PublisherCreateError};
use iceoryx2::port::server::Server as RrServer;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::server::ServerCreateError;
use std::collections::VecDeque;
use std::fmt::Debug;
use std::time::{Duration, Instant};

/// How often `gelsim serve` looks for requests without a wake-up.
const TICK: Duration = Duration::from_millis(250);
/// Least time between two removals of the resources of dead nodes (crashed clients); less
/// than `TICK`, so that every tick of `gelsim serve` removes them.
const CLEANUP_EVERY: Duration = Duration::from_millis(200);

type Port<Req, Resp> = RrServer<ipc::Service, Req, (), Resp, ()>;

/// Why a served call gave no observation.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// As in process: a rejected command, or a simulation that cannot go on.
    #[error(transparent)]
    Lockstep(#[from] LockstepError),
    /// The host refuses the call as a whole, nothing applied (e.g. a ROS 2 node paced by
    /// the wall clock refuses `step`); counted as a rejection.
    #[error("{0}")]
    Refused(String),
}

/// A simulation that answers a robot's requests: the [`Lockstep`] calls, on in-process
/// snapshots, plus the present observation (for failure replies).
pub trait Served {
    /// As [`Lockstep::step`].
    fn step(&mut self, commands: &[Command], advance: Advance) -> Result<Observation, ServeError>;
    /// As [`Lockstep::reset`].
    fn reset(&mut self) -> Result<Observation, ServeError>;
    /// As [`Lockstep::snapshot`].
    fn snapshot(&mut self) -> Result<Snapshot, ServeError>;
    /// As [`Lockstep::restore`].
    fn restore(&mut self, snapshot: &Snapshot) -> Result<Observation, ServeError>;
    /// The present observation.
    fn observe(&self) -> Observation;
}

impl Served for LocalSim {
    fn step(&mut self, commands: &[Command], advance: Advance) -> Result<Observation, ServeError> {
        Ok(Lockstep::step(self, commands, advance)?)
    }

    fn reset(&mut self) -> Result<Observation, ServeError> {
        Ok(Lockstep::reset(self)?)
    }

    fn snapshot(&mut self) -> Result<Snapshot, ServeError> {
        Ok(Lockstep::snapshot(self)?)
    }

    fn restore(&mut self, snapshot: &Snapshot) -> Result<Observation, ServeError> {
        Ok(Lockstep::restore(self, snapshot)?)
    }

    fn observe(&self) -> Observation {
        self.simulation().observe()
    }
}

/// The services of one robot, answered when the host polls.
#[derive(Debug)]
pub struct Endpoint {
    /// Wakes the host when a client has sent a request.
    requests: Listener<ipc::Service>,
    core: Core,
    /// Since when [`Endpoint::serve_next`] has answered without sleeping, if it is.
    answering_since: Option<Instant>,
}

/// A lockstep server of one robot (`gelsim serve`): an [`Endpoint`] around a [`LocalSim`].
#[derive(Debug)]
pub struct Server {
    endpoint: Endpoint,
    sim: LocalSim,
}

/// Everything the request handlers change, but the simulation.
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
    book: Book,
    /// Dead nodes whose resources were removed at start.
    cleaned_at_start: u64,
    /// When the dead nodes of these names were last looked for.
    cleaned: Instant,
}

/// What the endpoint keeps about the robot: its snapshots, the state stream, the count
/// of rejected calls.
#[derive(Debug)]
struct Book {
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

impl Endpoint {
    /// Serve a robot under `names`, keeping at most `max_snapshots` snapshots (≥ 1);
    /// `now` is its present observation. SIGINT and SIGTERM stay with the host.
    ///
    /// First removes the stale resources of dead nodes of these names (e.g. a SIGKILLed
    /// server). Fails if another live server serves `names`, or if the robot does not fit
    /// the wire form ([`super::wire::MAX_PIECES`], [`super::wire::MAX_LIMBS`]).
    pub fn open(
        names: ServiceNames,
        max_snapshots: usize,
        now: &Observation,
    ) -> Result<Self, IpcError> {
        Self::open_with(names, max_snapshots, now, SignalHandlingMode::Disabled)
    }

    fn open_with(
        names: ServiceNames,
        max_snapshots: usize,
        now: &Observation,
        signals: SignalHandlingMode,
    ) -> Result<Self, IpcError> {
        if max_snapshots == 0 {
            return Err(IpcError::Setup(
                "max_snapshots = 0: must be at least 1".to_string(),
            ));
        }
        WireObservation::new(now).map_err(|e| {
            IpcError::Setup(format!("this robot does not fit an IPC observation: {e}"))
        })?;
        let node = service::node(&names, End::Server, signals)?;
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
            book: Book {
                state: publisher(&services, &names)?,
                snapshots: VecDeque::new(),
                max_snapshots,
                next_handle: 1,
                rejected_commands: 0,
            },
            _node: node,
            names,
            cleaned_at_start: cleaned,
            cleaned: Instant::now(),
        };
        Ok(Endpoint {
            requests: Services::listener(&services.requests)?,
            core,
            answering_since: None,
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

    /// Calls refused or commands rejected since the start (as the replies report).
    pub fn rejected_commands(&self) -> u64 {
        self.core.book.rejected_commands
    }

    /// Publish `observation` on the `state` stream (a host that advances on its own
    /// publishes as it goes; after a served call the endpoint publishes by itself).
    pub fn publish_state(&mut self, observation: &Observation) {
        self.core.book.publish(&wire_observation(observation));
    }

    /// Wait until a client sends a request, `timeout` passes or a signal arrives
    /// (whichever is first: the host then looks at its own stop flag).
    fn wait(&self, timeout: Duration) -> Result<(), IpcError> {
        match self.requests.timed_wait(|_| {}, timeout) {
            Ok(_) | Err(ListenerWaitError::InterruptSignal) => Ok(()),
            Err(e) => Err(IpcError::Transport(format!("waiting for requests: {e}"))),
        }
    }

    /// Answer every waiting request by calling `served`, and at most every 200 ms remove the
    /// resources of dead nodes of these names; true if a request was answered. A client
    /// that dies mid-request only loses its reply; a bad request gets a reply saying why.
    pub fn poll(&mut self, served: &mut impl Served) -> bool {
        self.core.poll(&self.requests, served)
    }

    /// For a host that advances only in its clients' calls and looks at its own stop
    /// conditions between them: answer one round of waiting requests (at most one per
    /// service, so one `step` at a time), waiting up to `idle` for one; true if one was
    /// answered. Right after an answer it does not sleep but polls for the next request
    /// for up to [`service::POLL_BEFORE_SLEEP`] (a lockstep client's next call usually
    /// follows at once), for at most a tick in a row, after which it waits, drains the
    /// notifications and sees to dead nodes first.
    pub fn serve_next(
        &mut self,
        idle: Duration,
        served: &mut impl Served,
    ) -> Result<bool, IpcError> {
        let answering = self.answering_since.filter(|since| since.elapsed() < TICK);
        let answered = if answering.is_some() {
            self.core.answer_soon(|core| core.answer_round(served))
        } else {
            self.wait(idle)?;
            self.core.drain(&self.requests);
            let answered = self.core.answer_round(served);
            self.core.clean_up();
            answered
        };
        self.answering_since = answered.then(|| answering.unwrap_or_else(Instant::now));
        Ok(answered)
    }
}

impl Server {
    /// Serve `sim` under `names`, keeping at most `max_snapshots` snapshots (≥ 1); the
    /// server takes SIGINT and SIGTERM (they end [`Server::run`]). Fails as
    /// [`Endpoint::open`].
    pub fn start(
        sim: LocalSim,
        names: ServiceNames,
        max_snapshots: usize,
    ) -> Result<Self, IpcError> {
        let now = sim.simulation().observe();
        let signals = SignalHandlingMode::HandleTerminationRequests;
        let endpoint = Endpoint::open_with(names, max_snapshots, &now, signals)?;
        Ok(Server { endpoint, sim })
    }

    /// Dead nodes whose stale resources were removed at start.
    pub fn cleaned_dead_nodes(&self) -> u64 {
        self.endpoint.cleaned_dead_nodes()
    }

    /// `<prefix>/<namespace>` served.
    pub fn names(&self) -> &ServiceNames {
        self.endpoint.names()
    }

    /// Answer requests until SIGINT or SIGTERM. A client that dies mid-request only loses
    /// its reply; a bad request gets a reply saying why; either way the server goes on.
    pub fn run(&mut self) -> Result<(), IpcError> {
        let Server {
            endpoint: Endpoint { requests, core, .. },
            sim,
        } = self;
        let failed = |e: &dyn std::fmt::Display| IpcError::Setup(format!("waitset: {e}"));
        let waitset = WaitSetBuilder::new()
            .create::<ipc::Service>()
            .map_err(|e| failed(&e))?;
        let woken = waitset
            .attach_notification(requests)
            .map_err(|e| failed(&e))?;
        // A request whose wake-up was missed waits at most one tick; the poll of a tick
        // also removes the resources of dead nodes.
        let tick = waitset.attach_interval(TICK).map_err(|e| failed(&e))?;
        waitset
            .wait_and_process(|id| {
                if id.has_event_from(&woken) || id.has_event_from(&tick) {
                    core.poll_in_turn(requests, sim);
                }
                CallbackProgression::Continue
            })
            .map(|_| ())
            .map_err(|e| failed(&e))
    }
}

impl Core {
    /// [`Core::poll`] for `gelsim serve`, whose robot only advances in its clients' calls:
    /// after an answer it goes on answering without sleeping while the next request comes
    /// within [`service::POLL_BEFORE_SLEEP`] of the last (a lockstep client's next call
    /// usually follows at once), for at most a tick in all: the server then sees to its
    /// signals, and the notifications left pending wake it again at once. (A lockstep
    /// `gelsim node`, which checks its duration and stop flag between calls, does the same
    /// one call at a time through [`Endpoint::serve_next`].)
    fn poll_in_turn(
        &mut self,
        requests: &Listener<ipc::Service>,
        served: &mut impl Served,
    ) -> bool {
        let answered = self.poll(requests, served);
        let serving = Instant::now();
        let mut more = answered;
        while more && serving.elapsed() < TICK {
            more = self.answer_soon(|core| core.answer_all(served));
        }
        answered
    }

    /// Call `answer` until it answers a request, polling without sleeping for up to
    /// [`service::POLL_BEFORE_SLEEP`] from now; true if one came.
    fn answer_soon(&mut self, mut answer: impl FnMut(&mut Self) -> bool) -> bool {
        service::poll_briefly(Instant::now(), || answer(self).then_some(())).is_some()
    }

    /// [`Endpoint::poll`], the notifications coming on `requests`.
    fn poll(&mut self, requests: &Listener<ipc::Service>, served: &mut impl Served) -> bool {
        self.drain(requests);
        let answered = self.answer_all(served);
        self.clean_up();
        answered
    }

    /// Drain the notifications on `requests` (they only wake a waiting host).
    fn drain(&self, requests: &Listener<ipc::Service>) {
        if let Err(e) = requests.try_wait(|_| {}) {
            eprintln!("gelsim: {}: reading request events: {e}", self.names.root());
        }
    }

    /// At most every [`CLEANUP_EVERY`], remove the resources of dead nodes of these names.
    fn clean_up(&mut self) {
        if self.cleaned.elapsed() >= CLEANUP_EVERY {
            self.cleaned = Instant::now();
            // Idle here: no request of a dead client is held (see service::config).
            let cleaned = service::remove_dead_nodes(&self.names);
            if cleaned > 0 {
                eprintln!(
                    "gelsim: {}: removed the resources of {cleaned} dead node(s)",
                    self.names.root()
                );
            }
        }
    }

    /// Answer every waiting request by calling `served`, round after round
    /// ([`Core::answer_round`]) until none is left; true if there was one.
    fn answer_all(&mut self, served: &mut impl Served) -> bool {
        let mut answered = false;
        while self.answer_round(served) {
            answered = true;
        }
        answered
    }

    /// Answer at most one waiting request of each service (step first, then reset,
    /// restore, snapshot) by calling `served`, and tell the clients; true if there was one.
    /// A client's next call, sent on its reply, waits for the next round.
    fn answer_round(&mut self, served: &mut impl Served) -> bool {
        let mut any = false;
        let (book, observations) = (&mut self.book, &mut self.recent_observations);
        any |= answer(&self.step.receive(), "step", observations, |r| {
            book.on_step(served, r)
        });
        any |= answer(&self.reset.receive(), "reset", observations, |_| {
            let result = served.reset();
            book.reply(served, result)
        });
        any |= answer(&self.restore.receive(), "restore", observations, |r| {
            book.on_restore(served, r)
        });
        any |= answer(
            &self.snapshot.receive(),
            "snapshot",
            &mut self.recent_snapshots,
            |_| book.on_snapshot(served),
        );
        if any && let Err(e) = self.replied.notify() {
            eprintln!("gelsim: {}: notifying clients: {e}", self.names.root());
        }
        any
    }
}

impl Book {
    fn on_step(&mut self, served: &mut impl Served, request: &StepRequest) -> ObservationReply {
        match request.decode() {
            Ok((commands, advance)) => {
                let result = served.step(&commands, advance);
                self.reply(served, result)
            }
            Err(e) => {
                self.rejected_commands += 1;
                eprintln!("gelsim: step: malformed request: {e}");
                self.failure(served, STATUS_MALFORMED, 0, &e.to_string())
            }
        }
    }

    fn on_snapshot(&mut self, served: &mut impl Served) -> SnapshotReply {
        let failed = |message: &str| SnapshotReply {
            call_id: 0,
            status: STATUS_FAILED,
            handle: 0,
            message: Message::truncated(message),
        };
        match served.snapshot() {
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
            Err(ServeError::Refused(message)) => {
                self.rejected_commands += 1;
                failed(&message)
            }
            Err(e) => failed(&e.to_string()),
        }
    }

    fn on_restore(
        &mut self,
        served: &mut impl Served,
        request: &RestoreRequest,
    ) -> ObservationReply {
        let Some((_, snapshot)) = self.snapshots.iter().find(|(h, _)| *h == request.handle) else {
            let message = format!(
                "snapshot {} is unknown to this server: handles come from its snapshot \
                 replies, and it keeps the newest {}",
                request.handle, self.max_snapshots
            );
            return self.failure(served, STATUS_FAILED, 0, &message);
        };
        let result = served.restore(snapshot);
        self.reply(served, result)
    }

    fn publish(&mut self, observation: &WireObservation) {
        if let Err(e) = self.state.send_copy(*observation) {
            eprintln!("gelsim: publishing state: {e}");
        }
    }

    /// The reply for `result`; publishes the observation on `state` when it succeeded.
    fn reply(
        &mut self,
        served: &impl Served,
        result: Result<Observation, ServeError>,
    ) -> ObservationReply {
        match result {
            Ok(obs) => {
                let observation = wire_observation(&obs);
                self.publish(&observation);
                ObservationReply {
                    call_id: 0,
                    status: STATUS_OK,
                    command_index: 0,
                    rejected_commands: self.rejected_commands,
                    message: Message::default(),
                    observation,
                }
            }
            Err(ServeError::Lockstep(LockstepError::Command { index, source })) => {
                self.rejected_commands += 1;
                eprintln!("gelsim: step: command {index} rejected: {source}");
                self.failure(served, STATUS_REJECTED, index as u32, &source.to_string())
            }
            Err(ServeError::Refused(message)) => {
                self.rejected_commands += 1;
                self.failure(served, STATUS_FAILED, 0, &message)
            }
            Err(e @ ServeError::Lockstep(LockstepError::Sim(_))) => {
                eprintln!("gelsim: {e}");
                self.failure(served, STATUS_FAILED, 0, &e.to_string())
            }
        }
    }

    /// A failure reply carrying the present observation.
    fn failure(
        &self,
        served: &impl Served,
        status: u32,
        command_index: u32,
        message: &str,
    ) -> ObservationReply {
        ObservationReply {
            call_id: 0,
            status,
            command_index,
            rejected_commands: self.rejected_commands,
            message: Message::truncated(message),
            observation: wire_observation(&served.observe()),
        }
    }
}

fn wire_observation(obs: &Observation) -> WireObservation {
    WireObservation::new(obs).expect("Endpoint::open checked that the robot fits the wire")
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
                eprintln!("gelsim: {service}: reply not delivered (client gone?): {e}");
            }
            true
        }
        Ok(None) => false,
        Err(e) => {
            eprintln!("gelsim: {service}: receiving: {e}");
            false
        }
    }
}
