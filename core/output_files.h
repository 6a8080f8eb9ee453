// Writing a command's outputs all or nothing: each under a temporary name, then renamed, so that
// a failed or killed run leaves nothing under the final names (CONVENTIONS.md section 6).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace iblab {

struct output_file {
    std::string path;                               // the final name
    std::function<void(const std::string&)> write;  // writes the file to the path it is given
};

/// Makes the output folders, writes every file to a temporary name, then renames them; on a
/// failure removes the temporaries and rethrows.
void write_outputs(const std::vector<output_file>& files);

/// Writes text to exactly `path` (for .json files); throws iblab::error if it cannot.
void write_text(const std::string& path, const std::string& text);

/// Throws iblab::error unless `path` names an .exr file: checked before any work is done.
void check_exr_output(const std::string& path);

/// Throws iblab::error naming the output if it is one of the command's inputs, however either is
/// spelled (a link, another path to the same file): nothing iblab reads is ever written over.
/// Checked before any work is done.
void check_outputs_apart(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);

}  // namespace iblab
