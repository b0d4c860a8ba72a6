#pragma once

#include <string>

#include "undulate/mechanics/gait.hpp"

/// Text forms of gaits: the SPEC syntax of the command line and measured loops from files.
namespace undulate::mechanics_io {

/// Reads `undulate analyze`'s shape.csv (columns w1, w2) and fits one cycle.
mechanics::FourierGait read_measured_loop(const std::string& path, int harmonics);

/// Parses a gait SPEC: `circle:r=1[,cx=0,cy=0,direction=ccw]`,
/// `ellipse:a=6,sigma=0.5[,angle=45,cx,cy,direction=cw]`, `sinusoid:A=0.8,psi=90`,
/// `fourier:c0=x;y,a1=x;y,b1=x;y,...`, `file:PATH[,harmonics=3]`. Angles in degrees.
/// InputError naming the SPEC and the field for bad input, including any number beyond ±kMaxWindow
/// (1e6, the widest field window).
mechanics::FourierGait parse_gait(const std::string& spec);

/// The SPEC with field `key` set to `value` (replaced, or appended when absent), for sweeps.
std::string with_gait_field(const std::string& spec, const std::string& key,
                            const std::string& value);

}  // namespace undulate::mechanics_io
