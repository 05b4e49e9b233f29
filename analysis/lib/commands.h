// SPDX-License-Identifier: GPL-2.0-only
// Subcommands of bondgran-analyze. argv[0] is the subcommand name.
// They return the exit status (0 success) or throw InputError (1) / UsageError (2).
#pragma once

namespace bga {
int cmd_strain(int argc, char** argv);
int cmd_fractures(int argc, char** argv);
int cmd_faults(int argc, char** argv);
}  // namespace bga
