// The command line's declarations: every numeric option of every subcommand states the range of
// the values that mean something (a validator of cli/commands.cpp: POSITIVE, NON-NEGATIVE or
// "> X"), so that no value outside it reaches a method.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <regex>
#include <string>
#include <vector>

#include "cli/commands.h"

namespace iblab {
namespace {

struct declared_option {
    std::string command, name, type;  // type: CLI11's, "FLOAT:POSITIVE"
};

void collect(const CLI::App* app, const std::string& command, std::vector<declared_option>& out) {
    for (const CLI::Option* o : app->get_options())
        out.push_back({command, o->get_name(), o->get_type_name()});
    for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; }))
        collect(sub, command + " " + sub->get_name(), out);
}

std::vector<declared_option> every_option() {
    CLI::App app;
    int status = 0;
    cli::add_commands(app, status);
    std::vector<declared_option> options;
    collect(&app, "iblab", options);
    return options;
}

TEST(cli_options, every_numeric_option_states_its_range) {
    std::vector<declared_option> options = every_option();
    ASSERT_GT(options.size(), 80u);
    const std::regex numeric("^(INT|UINT|FLOAT)\\b.*"), range(":(POSITIVE|NON-NEGATIVE|> -?[0-9.]+)(:|$)");
    int numeric_options = 0;
    for (const declared_option& o : options) {
        if (!std::regex_match(o.type, numeric)) continue;
        ++numeric_options;
        EXPECT_TRUE(std::regex_search(o.type, range))
            << o.command << " " << o.name << " is " << o.type << ": a number without a stated range";
    }
    EXPECT_GT(numeric_options, 40);
}

TEST(cli_options, the_ranges_are_those_of_the_methods) {
    auto type_of = [options = every_option()](const std::string& command, const std::string& name) {
        for (const declared_option& o : options)
            if (o.command == command && o.name == name) return o.type;
        return std::string("(not declared)");
    };
    EXPECT_EQ(type_of("iblab approx", "--fresnel-power"), "FLOAT:POSITIVE");
    EXPECT_EQ(type_of("iblab fit image", "--fresnel-power"), "FLOAT:POSITIVE");
    EXPECT_EQ(type_of("iblab approx", "--eta"), "FLOAT:POSITIVE");
    EXPECT_EQ(type_of("iblab approx", "--shininess"), "FLOAT:POSITIVE");
    EXPECT_EQ(type_of("iblab fit fresnel", "--ior"), "FLOAT:> 1");
    EXPECT_EQ(type_of("iblab render", "--seed"), "UINT:NON-NEGATIVE");
    EXPECT_EQ(type_of("iblab render", "--max-depth"), "INT:NON-NEGATIVE");
    EXPECT_EQ(type_of("iblab study", "--repeats"), "INT:POSITIVE");
}

}  // namespace
}  // namespace iblab
