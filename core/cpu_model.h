// The CPU a figure was measured on, for the benchmarks and the study to print beside it.
#pragma once

#include <string>

namespace iblab {

/// /proc/cpuinfo's model name (lscpu's "Model name"), with its family and model numbers and the
/// widest vector extension the CPU has: "AMD EPYC (family 23 model 49, AVX2)". A hypervisor may
/// hide the name's generation ("AMD EPYC" is a Zen 2 and a Zen 5 alike, and their speeds differ),
/// the numbers and the extension still tell the two apart.
std::string cpu_model();

/// The same from the text of a /proc/cpuinfo and the widest extension's name.
std::string cpu_model(const std::string& cpuinfo, const std::string& vector_extension);

}  // namespace iblab
