//! # polylight-gpu: the wgpu/WGSL renderer (under construction)
