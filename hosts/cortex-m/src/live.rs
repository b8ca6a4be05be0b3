//! Live input through a `heapless::spsc::Queue`: the SysTick exception is the producer (as a
//! load cell's ADC interrupt would be), enqueuing the samples `rollchain_golden::sample(k)`
//! every [`PERIOD_TICKS`] ticks; the stepping loop is the consumer and holds each sample for
//! `LIVE_HOLD` steps. A full queue makes the producer keep its sample for the next interrupt
//! and an empty one makes the consumer wait (`wfi`), so no sample is lost or reordered and
//! the digest must equal that of the samples fed directly (`Live::fed_directly`, computed
//! natively as well).

use core::cell::RefCell;
use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::interrupt::Mutex;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use heapless::spsc::{Producer, Queue};
use rollchain_golden::{sample, Live, LIVE_SAMPLES};

/// Ticks between interrupts (40 instructions each): 3000 instructions, shorter than the
/// consumer's ten steps, so that the queue fills and the producer has to wait too.
const PERIOD_TICKS: u32 = 75;

/// Queue of 8 slots (7 samples in flight).
type SampleQueue = Queue<f32, 8>;

static PRODUCER: Mutex<RefCell<Option<Producer<'static, f32>>>> = Mutex::new(RefCell::new(None));
static NEXT: AtomicU32 = AtomicU32::new(0);
static FULL: AtomicU32 = AtomicU32::new(0);

/// Body of the SysTick exception while the live run is on: enqueue the next sample.
pub fn produce() {
    cortex_m::interrupt::free(|cs| {
        if let Some(p) = PRODUCER.borrow(cs).borrow_mut().as_mut() {
            let k = NEXT.load(Ordering::Relaxed);
            if k < LIVE_SAMPLES {
                if p.enqueue(sample(k)).is_ok() {
                    NEXT.store(k + 1, Ordering::Relaxed);
                } else {
                    FULL.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
    });
}

/// What the live run gives.
pub struct Report {
    /// Digest of every state of the run.
    pub digest: u64,
    /// Digest of the same samples fed directly on this target.
    pub direct: u64,
    /// Times the consumer found the queue empty and waited for the interrupt.
    pub waits: u32,
    /// Interrupts that found the queue full and kept their sample.
    pub full: u32,
}

/// Run the live demonstration on SysTick (its exception must call [`produce`]); `None` if
/// the queue was already taken.
pub fn run(mut syst: SYST) -> Option<(Report, SYST)> {
    let queue: &'static mut SampleQueue = cortex_m::singleton!(: SampleQueue = Queue::new())?;
    let (producer, mut consumer) = queue.split();
    cortex_m::interrupt::free(|cs| PRODUCER.borrow(cs).replace(Some(producer)));
    // the chain is built before the first interrupt, so that the consumer starts at an empty
    // queue (building it takes longer than one period: its tables' divisions)
    let (mut live, mut received, mut waits) = (Live::new(), 0, 0);
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(PERIOD_TICKS - 1);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
    while received < LIVE_SAMPLES {
        match consumer.dequeue() {
            Some(c) => {
                live.feed(c);
                received += 1;
            }
            None => {
                waits += 1;
                cortex_m::asm::wfi();
            }
        }
    }
    syst.disable_interrupt();
    syst.disable_counter();
    let report = Report {
        digest: live.digest(),
        direct: Live::fed_directly(),
        waits,
        full: FULL.load(Ordering::Relaxed),
    };
    Some((report, syst))
}
