//! Background work off the UI thread: one thread per kind of job, latest request wins. In
//! the browser, which has no threads, the newest request runs when the UI next polls.

#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};
#[cfg(not(target_arch = "wasm32"))]
use std::thread;

/// A background thread that runs `job` on the newest request it has received and sends the
/// result back. Requests queued while a job runs are collapsed to the newest one, so dragging
/// a slider never builds a backlog. The UI polls [`Worker::poll`] each frame; the thread asks
/// egui for a repaint when a result is ready.
#[cfg(not(target_arch = "wasm32"))]
#[derive(Debug)]
pub struct Worker<Req, Resp> {
    requests: Sender<(u64, Req)>,
    results: Receiver<(u64, Resp)>,
    sent: u64,
    received: u64,
}

#[cfg(not(target_arch = "wasm32"))]
impl<Req: Send + 'static, Resp: Send + 'static> Worker<Req, Resp> {
    /// Starts the thread (named `name`). `repaint` is called after each result is sent.
    pub fn spawn(
        name: &str,
        job: impl FnMut(Req) -> Resp + Send + 'static,
        repaint: impl Fn() + Send + 'static,
    ) -> Self {
        let (requests, inbox) = mpsc::channel::<(u64, Req)>();
        let (outbox, results) = mpsc::channel();
        let mut job = job;
        let spawned = thread::Builder::new().name(name.into()).spawn(move || {
            while let Ok(mut next) = inbox.recv() {
                // Collapse the queue to its newest request.
                loop {
                    match inbox.try_recv() {
                        Ok(newer) => next = newer,
                        Err(TryRecvError::Empty) => break,
                        Err(TryRecvError::Disconnected) => return,
                    }
                }
                let (id, req) = next;
                let resp = job(req);
                if outbox.send((id, resp)).is_err() {
                    return;
                }
                repaint();
            }
        });
        if let Err(e) = spawned {
            // Without a thread the requests go nowhere; the UI shows "working" forever rather than
            // crash. Spawning fails only when the OS is out of threads.
            eprintln!("viewer: cannot start the {name} thread: {e}");
        }
        Self {
            requests,
            results,
            sent: 0,
            received: 0,
        }
    }

    /// Queues `req`; returns its id (increasing).
    pub fn request(&mut self, req: Req) -> u64 {
        self.sent += 1;
        let _ = self.requests.send((self.sent, req));
        self.sent
    }

    /// The newest result that arrived since the last call, if any (older ones are dropped).
    pub fn poll(&mut self) -> Option<(u64, Resp)> {
        let mut newest = None;
        while let Ok((id, resp)) = self.results.try_recv() {
            self.received = id;
            newest = Some((id, resp));
        }
        newest
    }

    /// Whether a request is still being worked on.
    pub fn busy(&self) -> bool {
        self.received < self.sent
    }

    /// Id of the newest request sent.
    pub fn latest(&self) -> u64 {
        self.sent
    }
}

/// The browser's worker: no thread; [`Worker::poll`] runs the newest request.
#[cfg(target_arch = "wasm32")]
pub struct Worker<Req, Resp> {
    job: Box<dyn FnMut(Req) -> Resp>,
    pending: Option<(u64, Req)>,
    sent: u64,
}

#[cfg(target_arch = "wasm32")]
impl<Req, Resp> std::fmt::Debug for Worker<Req, Resp> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Worker")
            .field("sent", &self.sent)
            .field("pending", &self.pending.is_some())
            .finish_non_exhaustive()
    }
}

#[cfg(target_arch = "wasm32")]
impl<Req: 'static, Resp: 'static> Worker<Req, Resp> {
    /// Keeps `job` for [`Worker::poll`] (`name` and `repaint` are the desktop's).
    pub fn spawn(
        name: &str,
        job: impl FnMut(Req) -> Resp + Send + 'static,
        repaint: impl Fn() + Send + 'static,
    ) -> Self {
        let _ = (name, repaint);
        Self {
            job: Box::new(job),
            pending: None,
            sent: 0,
        }
    }

    /// Queues `req` (replacing one not yet run); returns its id (increasing).
    pub fn request(&mut self, req: Req) -> u64 {
        self.sent += 1;
        self.pending = Some((self.sent, req));
        self.sent
    }

    /// Runs the newest request, if any, and returns its result.
    pub fn poll(&mut self) -> Option<(u64, Resp)> {
        let (id, req) = self.pending.take()?;
        Some((id, (self.job)(req)))
    }

    /// Whether a request waits to run.
    pub fn busy(&self) -> bool {
        self.pending.is_some()
    }

    /// Id of the newest request sent.
    pub fn latest(&self) -> u64 {
        self.sent
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    #[test]
    fn the_newest_request_wins() {
        let mut w = Worker::spawn("test", |x: u32| x * 2, || {});
        for x in 0..50 {
            w.request(x);
        }
        let deadline = Instant::now() + Duration::from_secs(10);
        let mut last = None;
        while w.busy() && Instant::now() < deadline {
            if let Some(r) = w.poll() {
                last = Some(r);
            }
            thread::sleep(Duration::from_millis(1));
        }
        assert_eq!(last, Some((50, 98)));
    }
}
