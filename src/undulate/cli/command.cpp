#include "undulate/cli/command.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "undulate/cli/thread_placement.hpp"
#include "undulate/core/error.hpp"
#include "undulate/core/version.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/mechanics/vector_isa.hpp"

namespace undulate::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {analyze_command(), batch_command(),   demo_command(),
                                           field_command(),   gait_command(),    optimize_command(),
                                           paper_command(),   presets_command(), sweep_command()};
  return all;
}

void add_model_arguments(CLI::App& app, ModelArguments& arguments, const std::string& default_out) {
  app.add_option("MODEL", arguments.model,
                 "model TOML file or preset name (see `undulate presets`)")
      ->required();
  app.add_option("--set", arguments.overrides,
                 "override a model value, e.g. --set substrate.drag_ratio=3 (repeatable)")
      ->allow_extra_args(false);
  arguments.out = default_out;
  app.add_option("--out", arguments.out, "output folder")->capture_default_str();
}

void build_app(CLI::App& app, GlobalOptions& global, std::function<void()>& action) {
  app.description(
      "undulate: geometric mechanics of undulatory and limbed locomotion.\n"
      "Exit codes: 0 ok, 1 a computation failed, 2 bad input or usage.");
  app.set_version_flag("--version", std::string("undulate ") + kVersion);
  app.add_flag("-q,--quiet", global.quiet, "no progress output on stderr");
  app.require_subcommand(1);
  app.fallthrough();
  for (const auto& command : commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    auto run_action = command.attach(*sub, global);
    sub->callback([&action, &global, run_action, distributed = command.distributed] {
      if (global.root || distributed) action = run_action;
    });
  }
}

namespace {
// grow_heap_in_huge_pages' block below the first huge page (volatile: the compiler may not drop
// the allocation).
void* volatile g_below_boundary = nullptr;
}  // namespace

void grow_heap_in_huge_pages() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  constexpr int kHeapBytes = 64 << 20;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum
  mallopt(M_TRIM_THRESHOLD, 2 * kHeapBytes);
  mallopt(M_TOP_PAD, kHeapBytes);
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  // The heap's free top chunk, which ends at the break.
  const auto top = [] { return reinterpret_cast<std::uintptr_t>(sbrk(0)) - mallinfo2().keepcost; };
  // More than the heap's free top: malloc grows the heap by the block and the pad; freed, the
  // block returns to the top, kept there by the trim threshold (volatile: the compiler may not
  // drop the pair).
  const std::size_t size = mallinfo2().keepcost + (std::size_t{1} << 20);
  void* volatile block = std::malloc(size);
  // The block's end and the top chunk's header malloc writes past it.
  const auto written = reinterpret_cast<std::uintptr_t>(block) + size + 4 * sizeof(std::size_t);
  std::free(block);
  const auto start = (top() + page - 1) / page * page;
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (end <= start) return;
  madvise(reinterpret_cast<void*>(start), end - start, MADV_HUGEPAGE);
  // A huge page is only had where its whole aligned 2 MiB had no page before the madvise: malloc
  // wrote its chunk headers at the top and past the block. A block that is never freed takes the
  // heap up to the next boundary past both (virtual memory only: its pages are never touched),
  // so that the arrays allocated after it start on a huge page.
  const std::uintptr_t boundary = (std::max(top(), written) / kHugePage + 1) * kHugePage;
  if (boundary + kHugePage < end)
    g_below_boundary = std::malloc(boundary - top() - sizeof(std::size_t));
#endif
}

void run_beside(const std::function<void()>& work, const std::function<void()>& beside) {
  std::exception_ptr failures[2];
#pragma omp parallel num_threads(std::min(2, omp_get_max_threads()))
  {
    if (omp_get_thread_num() == 0) {
      failures[0] = failure_of(work);
      if (omp_get_num_threads() == 1) failures[1] = failure_of(beside);
    } else {
      failures[1] = failure_of(beside);
    }
  }
  for (const auto& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

std::string name_set_flags(std::string message, const std::vector<std::string>& overrides) {
  for (const auto& assignment : overrides) {
    // The library's label is always followed by ": " (io::ConfigTable::location).
    const std::string library = "override " + assignment + ":";
    const std::string flag = "--set " + assignment + ":";
    for (auto at = message.find(library); at != std::string::npos;
         at = message.find(library, at + flag.size())) {
      message.replace(at, library.size(), flag);
    }
  }
  return message;
}

int run(int argc, char** argv, const Context& context) {
  GlobalOptions global;
  for (int i = 0; i < argc; ++i) global.command_line += (i ? " " : "") + std::string(argv[i]);
  global.tasks = context.tasks;
  global.root = context.root;
  // The one-line error: on stderr, or kept for the job where this process does not report.
  const auto fail = [&context](int code, const std::string& line) {
    if (context.root || context.error == nullptr) {
      std::cerr << line << '\n';
    } else {
      *context.error = line;
    }
    return code;
  };
  CLI::App app;
  std::function<void()> action;
  try {
    // The OpenMP team starts meanwhile (thread_placement.hpp).
    release_thread_team([&] {
      build_app(app, global, action);
      app.parse(argc, argv);
    });
  } catch (const CLI::ParseError& e) {
    const bool usage = dynamic_cast<const CLI::CallForHelp*>(&e) != nullptr ||
                       dynamic_cast<const CLI::CallForAllHelp*>(&e) != nullptr ||
                       dynamic_cast<const CLI::CallForVersion*>(&e) != nullptr;
    if (usage) return context.root ? app.exit(e) : e.get_exit_code();
    return fail(2, "undulate: " + std::string(e.what()) + " (see --help)");
  }
  // The --set values as typed, so that errors name the flag where the library says "override".
  std::vector<std::string> overrides;
  for (const CLI::App* sub : app.get_subcommands()) {
    if (const CLI::Option* set = sub->get_option_no_throw("--set")) {
      overrides.insert(overrides.end(), set->results().begin(), set->results().end());
    }
  }
  io::install_cleanup_handlers();
  try {
    // An unusable UNDULATE_VECTOR_ISA is named before any work starts.
    mechanics::vector_isa();
    if (action) action();
    // A full disk or a closed stdout must not pass for success (`presets show X > /dev/full`).
    std::cout.flush();
    if (!std::cout) {
      return fail(1, "undulate: error: writing to standard output failed (disk full or closed?)");
    }
    return 0;
  } catch (const std::bad_alloc&) {
    return fail(1, "undulate: computation failed: out of memory");
  } catch (const InputError& e) {
    return fail(2, "undulate: error: " + name_set_flags(e.what(), overrides));
  } catch (const std::exception& e) {
    return fail(1, "undulate: computation failed: " + name_set_flags(e.what(), overrides));
  }
}

}  // namespace undulate::cli
