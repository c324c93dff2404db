//! Per-pass GPU time from timestamp queries, where the device has them.
//!
//! The queries of a frame are resolved into one of a few read-back buffers, mapped
//! asynchronously after the submission: a caller that waits reads them at once, the viewer reads
//! them a frame or two later without ever blocking on the GPU. A frame that finds every buffer
//! still in flight goes untimed.

use crate::Gpu;
use std::sync::{Arc, Mutex};

/// Read-back buffers in flight at once.
const SLOTS: usize = 3;

#[derive(Debug, Clone, Copy, PartialEq)]
enum SlotState {
    Free,
    Pending { frame: u64, steps: usize },
    Mapped { frame: u64, steps: usize },
    Failed,
}

struct Slot {
    readback: wgpu::Buffer,
    state: Arc<Mutex<SlotState>>,
}

impl Slot {
    fn state(&self) -> SlotState {
        *self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn set(&self, s: SlotState) {
        *self.state.lock().unwrap_or_else(|p| p.into_inner()) = s;
    }
}

pub struct Timestamps {
    pub set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    slots: Vec<Slot>,
    capacity: u32,
}

impl Timestamps {
    /// Two queries (begin, end) per step.
    pub fn new(gpu: &Gpu, steps: usize) -> Option<Timestamps> {
        if !gpu.timestamps || steps == 0 {
            return None;
        }
        let capacity = (steps * 2) as u32;
        let set = gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("pass timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: capacity,
        });
        let size = u64::from(capacity) * 8;
        let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps"),
            size,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let slots = (0..SLOTS)
            .map(|_| Slot {
                readback: gpu.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("timestamps readback"),
                    size,
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                }),
                state: Arc::new(Mutex::new(SlotState::Free)),
            })
            .collect();
        Some(Timestamps {
            set,
            resolve,
            slots,
            capacity,
        })
    }

    /// A read-back buffer not in flight, if any.
    pub fn free_slot(&self) -> Option<usize> {
        self.slots.iter().position(|s| s.state() == SlotState::Free)
    }

    /// Resolves the queries of the first `steps` executed steps into `slot` (a change-driven
    /// frame may execute fewer than the plan has; the others were not written this frame).
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder, slot: usize, steps: usize) {
        let count = (steps as u32 * 2).min(self.capacity);
        if count == 0 {
            return;
        }
        encoder.resolve_query_set(&self.set, 0..count, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(
            &self.resolve,
            0,
            &self.slots[slot].readback,
            0,
            u64::from(count) * 8,
        );
    }

    /// After the frame's submission: maps `slot` once the GPU is done with it.
    pub fn map(&self, slot: usize, frame: u64, steps: usize) {
        let s = &self.slots[slot];
        s.set(SlotState::Pending { frame, steps });
        let state = s.state.clone();
        s.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                let mut st = state.lock().unwrap_or_else(|p| p.into_inner());
                *st = match (r, *st) {
                    (Ok(()), SlotState::Pending { frame, steps }) => {
                        SlotState::Mapped { frame, steps }
                    }
                    _ => SlotState::Failed,
                };
            });
    }

    /// Milliseconds per executed step of the oldest frame whose queries are readable, with the
    /// frame's number. Never waits: the caller polls the device (or waited for it).
    pub fn take(&self, gpu: &Gpu) -> Option<(u64, Vec<f64>)> {
        let period = f64::from(gpu.queue.get_timestamp_period());
        let mut ready: Vec<(u64, usize, usize)> = Vec::new();
        for (i, s) in self.slots.iter().enumerate() {
            match s.state() {
                SlotState::Mapped { frame, steps } => ready.push((frame, steps, i)),
                SlotState::Failed => s.set(SlotState::Free),
                _ => {}
            }
        }
        let &(frame, steps, i) = ready.iter().min()?;
        let s = &self.slots[i];
        let times: Option<Vec<u64>> = s
            .readback
            .slice(..)
            .get_mapped_range()
            .ok()
            .map(|mapped| bytemuck::cast_slice::<u8, u64>(&mapped).to_vec());
        s.readback.unmap();
        s.set(SlotState::Free);
        let times = times?;
        Some((
            frame,
            times
                .chunks_exact(2)
                .take(steps)
                .map(|p| p[1].saturating_sub(p[0]) as f64 * period * 1e-6)
                .collect(),
        ))
    }
}
