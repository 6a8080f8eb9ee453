// cpu_model: the name a hypervisor leaves, with the numbers and the extension that tell CPUs apart.
#include <gtest/gtest.h>

#include "core/cpu_model.h"

namespace iblab {
namespace {

// Two processors, as /proc/cpuinfo lists them: only the first one's block is read.
const char* zen2 =
    "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 23\nmodel\t\t: 49\n"
    "model name\t: AMD EPYC\nstepping\t: 0\n\n"
    "processor\t: 1\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\nmodel\t\t: 2\nmodel name\t: Other\n";

TEST(cpu_model, gives_the_name_the_family_the_model_and_the_vector_extension) {
    EXPECT_EQ(cpu_model(zen2, "AVX2"), "AMD EPYC (family 23 model 49, AVX2)");
}

TEST(cpu_model, says_what_it_does_not_know) {
    EXPECT_EQ(cpu_model("processor\t: 0\nmodel name\t: Some CPU\n", "SSE2"), "Some CPU (SSE2)");
    EXPECT_EQ(cpu_model("", "AVX-512"), "unknown CPU (AVX-512)");
}

TEST(cpu_model, of_this_machine_names_its_vector_extension) {
    std::string m = cpu_model();
    EXPECT_NE(m.find(" ("), std::string::npos) << m;
    bool named = false;
    for (const char* extension : {"AVX-512)", "AVX2)", "AVX)", "SSE2)"})
        named = named || m.ends_with(extension);
    EXPECT_TRUE(named) << m;
}

}  // namespace
}  // namespace iblab
