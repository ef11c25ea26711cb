// The CUDA path of CloudGenerator: buffers allocated once per camera size, pinned host memory,
// one upload of raw depth (and IR or color) and one download of the cloud, in row chunks on two
// streams so that copies and kernels overlap.
#include "percept/cloud/Kernels.hpp"
#include "percept/cloud/internal/CudaCloud.hpp"

#include <cuda_runtime.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace percept::cloud::internal {

namespace {

void Check(cudaError_t e, const char* what) {
    if (e != cudaSuccess) {
        // percept::Error is a std::runtime_error; this file avoids the fmt dependency.
        throw std::runtime_error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(e));
    }
}

constexpr int kChunks = 4;

__global__ void UnprojectKernel(const std::uint16_t* depth, const std::uint16_t* ir,
                                const std::uint8_t* rgb, const float* rays, int begin, int end,
                                float unit_m, float min_m, float max_m, int color_mode,
                                kernels::IrScale ir_scale, float* x, float* y, float* z,
                                std::uint8_t* rgb_out) {
    const int i = begin + blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= end) return;
    const float d = kernels::DepthMetres(depth[i], unit_m, min_m, max_m);
    kernels::Unproject(rays[2 * i], rays[2 * i + 1], d, x[i], y[i], z[i]);
    if (color_mode == 1) {
        const std::uint8_t v = kernels::RescaleIr(ir[i], ir_scale);
        rgb_out[3 * i] = rgb_out[3 * i + 1] = rgb_out[3 * i + 2] = v;
    } else if (color_mode == 2) {
        rgb_out[3 * i] = rgb[3 * i];
        rgb_out[3 * i + 1] = rgb[3 * i + 1];
        rgb_out[3 * i + 2] = rgb[3 * i + 2];
    }
}

}  // namespace

struct CudaCloud::State {
    int n = 0;
    std::uint16_t *d_depth = nullptr, *d_ir = nullptr;
    std::uint8_t *d_rgb = nullptr, *d_rgb_out = nullptr;
    float *d_rays = nullptr, *d_xyz = nullptr;
    std::uint16_t *h_depth = nullptr, *h_ir = nullptr;
    std::uint8_t *h_rgb = nullptr, *h_rgb_out = nullptr;
    float* h_xyz = nullptr;
    cudaStream_t streams[2] = {nullptr, nullptr};
};

CudaCloud::CudaCloud(int width, int height, const float* rays) : s_(std::make_unique<State>()) {
    State& s = *s_;
    s.n = width * height;
    const std::size_t n = static_cast<std::size_t>(s.n);
    Check(cudaMalloc(&s.d_depth, n * sizeof(std::uint16_t)), "allocating depth");
    Check(cudaMalloc(&s.d_ir, n * sizeof(std::uint16_t)), "allocating IR");
    Check(cudaMalloc(&s.d_rgb, 3 * n), "allocating color");
    Check(cudaMalloc(&s.d_rgb_out, 3 * n), "allocating cloud color");
    Check(cudaMalloc(&s.d_rays, 2 * n * sizeof(float)), "allocating rays");
    Check(cudaMalloc(&s.d_xyz, 3 * n * sizeof(float)), "allocating the cloud");
    Check(cudaMallocHost(&s.h_depth, n * sizeof(std::uint16_t)), "pinning depth");
    Check(cudaMallocHost(&s.h_ir, n * sizeof(std::uint16_t)), "pinning IR");
    Check(cudaMallocHost(&s.h_rgb, 3 * n), "pinning color");
    Check(cudaMallocHost(&s.h_rgb_out, 3 * n), "pinning cloud color");
    Check(cudaMallocHost(&s.h_xyz, 3 * n * sizeof(float)), "pinning the cloud");
    Check(cudaMemcpy(s.d_rays, rays, 2 * n * sizeof(float), cudaMemcpyHostToDevice), "uploading rays");
    for (cudaStream_t& st : s.streams) Check(cudaStreamCreate(&st), "creating a stream");
}

CudaCloud::~CudaCloud() {
    State& s = *s_;
    for (cudaStream_t st : s.streams) {
        if (st) cudaStreamDestroy(st);
    }
    cudaFree(s.d_depth);
    cudaFree(s.d_ir);
    cudaFree(s.d_rgb);
    cudaFree(s.d_rgb_out);
    cudaFree(s.d_rays);
    cudaFree(s.d_xyz);
    cudaFreeHost(s.h_depth);
    cudaFreeHost(s.h_ir);
    cudaFreeHost(s.h_rgb);
    cudaFreeHost(s.h_rgb_out);
    cudaFreeHost(s.h_xyz);
}

void CudaCloud::Process(const std::uint16_t* depth, const std::uint16_t* ir, const std::uint8_t* rgb,
                        float unit_m, float min_m, float max_m, int color_mode, int ir_lo,
                        int ir_range, int ir_scale_q16, float* x, float* y, float* z,
                        std::uint8_t* rgb_out) {
    State& s = *s_;
    kernels::IrScale ir_scale;
    ir_scale.lo = ir_lo;
    ir_scale.range = ir_range;
    ir_scale.scale_q16 = ir_scale_q16;
    const int n = s.n;
    std::memcpy(s.h_depth, depth, static_cast<std::size_t>(n) * sizeof(std::uint16_t));
    if (color_mode == 1) std::memcpy(s.h_ir, ir, static_cast<std::size_t>(n) * sizeof(std::uint16_t));
    if (color_mode == 2) std::memcpy(s.h_rgb, rgb, 3 * static_cast<std::size_t>(n));
    float* dx = s.d_xyz;
    float* dy = s.d_xyz + n;
    float* dz = s.d_xyz + 2 * n;
    const int chunk = (n + kChunks - 1) / kChunks;
    for (int c = 0; c < kChunks; ++c) {
        const int b = c * chunk, e = std::min(n, b + chunk);
        if (b >= e) break;
        const std::size_t m = static_cast<std::size_t>(e - b);
        cudaStream_t st = s.streams[c % 2];
        Check(cudaMemcpyAsync(s.d_depth + b, s.h_depth + b, m * 2, cudaMemcpyHostToDevice, st), "upload");
        if (color_mode == 1) Check(cudaMemcpyAsync(s.d_ir + b, s.h_ir + b, m * 2, cudaMemcpyHostToDevice, st), "upload");
        if (color_mode == 2) Check(cudaMemcpyAsync(s.d_rgb + 3 * b, s.h_rgb + 3 * b, 3 * m, cudaMemcpyHostToDevice, st), "upload");
        const int threads = 256;
        const int blocks = static_cast<int>((m + threads - 1) / threads);
        UnprojectKernel<<<blocks, threads, 0, st>>>(s.d_depth, s.d_ir, s.d_rgb, s.d_rays, b, e, unit_m,
                                                    min_m, max_m, color_mode, ir_scale, dx, dy, dz,
                                                    s.d_rgb_out);
        Check(cudaGetLastError(), "launching the kernel");
        for (int k = 0; k < 3; ++k) {
            Check(cudaMemcpyAsync(s.h_xyz + k * n + b, s.d_xyz + k * n + b, m * sizeof(float),
                                  cudaMemcpyDeviceToHost, st), "download");
        }
        if (color_mode != 0) {
            Check(cudaMemcpyAsync(s.h_rgb_out + 3 * b, s.d_rgb_out + 3 * b, 3 * m,
                                  cudaMemcpyDeviceToHost, st), "download");
        }
    }
    for (cudaStream_t st : s.streams) Check(cudaStreamSynchronize(st), "synchronizing");
    std::memcpy(x, s.h_xyz, n * sizeof(float));
    std::memcpy(y, s.h_xyz + n, n * sizeof(float));
    std::memcpy(z, s.h_xyz + 2 * n, n * sizeof(float));
    if (color_mode != 0) std::memcpy(rgb_out, s.h_rgb_out, 3 * static_cast<std::size_t>(n));
}

int CudaDeviceCount() {
    int n = 0;
    if (cudaGetDeviceCount(&n) != cudaSuccess) return 0;
    return n;
}

std::string CudaDeviceName() {
    cudaDeviceProp p{};
    if (CudaDeviceCount() == 0 || cudaGetDeviceProperties(&p, 0) != cudaSuccess) return "no CUDA device";
    return p.name;
}

}  // namespace percept::cloud::internal
