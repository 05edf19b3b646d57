"""Bazel rules for cooking assets with stereotoon (docs/pipeline.md, "Bazel").

    load("@stereotoon_rules//:defs.bzl", "stereotoon_bake", "stereotoon_bake_folder")

    stereotoon_bake(
        name = "hero",                 # → hero.glb (+ hero.drc, hero.report.json)
        src = "models/hero.gltf",      # OBJ/PLY/OFF/STL/glTF/GLB
        data = ["models/hero.bin", "models/hero_albedo.png"],  # files the src refers to
        views = "views.json",
        opts = ["--size", "512x512"],
        drc = True,
    )

    stereotoon_bake_folder(
        name = "cooked",               # a filegroup of every asset below
        srcs = glob(["models/*.obj"]), # one stereotoon_bake per mesh, named models/<stem>
        views = "views.json",
    )

Each bake is one action (mnemonic StereotoonBake) whose inputs are exactly the mesh, its `data`
files, the views file, the tool and the tool's runtime fingerprint (repositories.bzl), and
whose environment is exactly the fixed dictionary below (nothing from the client's shell):
the outputs are a pure function of the inputs, so Bazel's sandboxes, --disk_cache and
--remote_cache share them between machines.
"""

MESH_EXTENSIONS = [".obj", ".ply", ".off", ".stl", ".gltf", ".glb",
                   ".OBJ", ".PLY", ".OFF", ".STL", ".GLTF", ".GLB"]

# Options the rule sets itself, or that would read or write files Bazel does not know about.
_RESERVED = {
    "-o": "the rule names the output (<name>.glb)",
    "--output": "the rule names the output (<name>.glb)",
    "--drc": "use drc = True",
    "--write-drc": "use drc = True",
    "--out-dir": "one stereotoon_bake per mesh (stereotoon_bake_folder for a folder)",
    "--report": "use report = True (the default)",
    "--depfile": "Bazel knows the inputs: declare extra files in data",
    "--cache": "Bazel caches the action (--disk_cache / --remote_cache)",
    "-j": "Bazel schedules the actions (--jobs)",
    "--jobs": "Bazel schedules the actions (--jobs)",
    "--views": "use views = ...",
    "--threads": "use threads = N",
    "-q": "use quiet = True",
    "--quiet": "use quiet = True",
    "-v": "verbose output is not an asset",
    "--verbose": "verbose output is not an asset",
}

# The whole environment of a bake action. OMP_WAIT_POLICY: idle OpenMP threads do not spin
# (parallel actions share cores). MESA_SHADER_CACHE_DISABLE: llvmpipe does not read or write
# a shader cache under $HOME (a file outside the declared inputs). docs/pipeline.md lists the
# variables that matter and why none of the others can change the bytes.
BAKE_ENV = {
    "OMP_WAIT_POLICY": "PASSIVE",
    "MESA_SHADER_CACHE_DISABLE": "true",
}

StereotoonBakeInfo = provider(
    doc = "The files of one cooked asset.",
    fields = {
        "glb": "the baked .glb",
        "drc": "the Draco .drc, or None",
        "report": "the bake report (JSON, no timings), or None",
        "src": "the input mesh",
    },
)

def _check_opts(label, opts):
    for opt in opts:
        flag = opt.split("=", 1)[0]
        if flag in _RESERVED:
            fail("%s: opts must not contain %s: %s" % (label, flag, _RESERVED[flag]))
        if not flag.startswith("-") and "/" in opt:
            fail(("%s: opts value '%s' looks like a path: files must be declared " +
                  "(src, views, data), not passed in opts") % (label, opt))

def _stereotoon_bake_impl(ctx):
    _check_opts(ctx.label, ctx.attr.opts)
    if ctx.attr.threads < 1:
        fail("%s: threads must be >= 1 (a fixed count keeps the command line, and so the " +
             "cache key, the same on every machine)" % ctx.label)
    src = ctx.file.src
    glb = ctx.actions.declare_file(ctx.label.name + ".glb")
    outputs = [glb]
    args = ctx.actions.args()
    args.add("bake")
    args.add(src)
    args.add("-o", glb)
    drc = None
    if ctx.attr.drc:
        drc = ctx.actions.declare_file(ctx.label.name + ".drc")
        outputs.append(drc)
        args.add("--drc", drc)
    report = None
    if ctx.attr.report:
        report = ctx.actions.declare_file(ctx.label.name + ".report.json")
        outputs.append(report)
        args.add("--report", report)
        args.add("--no-timings")
    inputs = [src] + ctx.files.data
    if ctx.file.views:
        inputs.append(ctx.file.views)
        args.add("--views", ctx.file.views)
    if ctx.file.tool_runtime:
        inputs.append(ctx.file.tool_runtime)
    args.add("--threads", str(ctx.attr.threads))
    if ctx.attr.quiet:
        args.add("-q")
    args.add_all(ctx.attr.opts)

    requirements = {"block-network": ""}
    if ctx.attr.threads > 1:
        requirements["cpu:%d" % ctx.attr.threads] = ""
    ctx.actions.run(
        executable = ctx.executable.tool,
        arguments = [args],
        inputs = inputs,
        outputs = outputs,
        env = BAKE_ENV,
        use_default_shell_env = False,
        mnemonic = "StereotoonBake",
        progress_message = "Cooking %s" % ctx.label,
        execution_requirements = requirements,
    )
    return [
        DefaultInfo(files = depset(outputs)),
        StereotoonBakeInfo(glb = glb, drc = drc, report = report, src = src),
        OutputGroupInfo(
            glb = depset([glb]),
            drc = depset([drc] if drc else []),
            report = depset([report] if report else []),
        ),
    ]

stereotoon_bake = rule(
    implementation = _stereotoon_bake_impl,
    doc = "Cooks one mesh into <name>.glb (and optionally <name>.drc, <name>.report.json).",
    attrs = {
        "src": attr.label(
            mandatory = True,
            allow_single_file = MESH_EXTENSIONS,
            doc = "The input mesh: OBJ, PLY, OFF, STL, glTF (.gltf/.glb).",
        ),
        "data": attr.label_list(
            allow_files = True,
            doc = "Files the input refers to (glTF buffers and textures, OBJ .mtl and " +
                  "textures), placed at their paths next to src. Undeclared files are not " +
                  "in the sandbox, so a missing one fails the bake instead of being read " +
                  "behind Bazel's back.",
        ),
        "views": attr.label(
            allow_single_file = [".json"],
            doc = "The views/keyframes file (interfaces.md); default: the tool's default view.",
        ),
        "opts": attr.string_list(
            doc = "Further `stereotoon bake` options (--size, --solver, --no-draco, ...). " +
                  "Part of the cache key. File-naming and scheduling options are refused.",
        ),
        "drc": attr.bool(default = False, doc = "Also write <name>.drc."),
        "report": attr.bool(
            default = True,
            doc = "Also write <name>.report.json (the bake report without wall-clock timings).",
        ),
        "threads": attr.int(
            default = 1,
            doc = "Worker threads per bake. Output bytes do not depend on it, but it is on the " +
                  "command line, so keep it the same on machines that share a cache. Bazel " +
                  "runs --jobs bakes at once: 1 thread each uses every core on many assets.",
        ),
        "quiet": attr.bool(default = False, doc = "Pass -q (no 'wrote ...' lines, no warnings)."),
        "tool": attr.label(
            default = Label("@stereotoon//:stereotoon"),
            executable = True,
            cfg = "exec",
            allow_single_file = True,
            doc = "The stereotoon executable (default: the stereotoon_tool repository).",
        ),
        "tool_runtime": attr.label(
            default = Label("@stereotoon//:runtime.txt"),
            allow_single_file = True,
            doc = "The tool's runtime fingerprint (versions of the shared libraries it loads); " +
                  "an input of every bake so that differing machines do not share entries.",
        ),
    },
)

def _asset_name(src, strip_prefix):
    name = src
    if strip_prefix:
        if not name.startswith(strip_prefix):
            fail("stereotoon_bake_folder: %s does not start with strip_prefix %s" %
                 (src, strip_prefix))
        name = name[len(strip_prefix):]
    dot = name.rfind(".")
    if dot > name.rfind("/") + 1:
        name = name[:dot]
    return name

def stereotoon_bake_folder(
        name,
        srcs,
        views = None,
        opts = [],
        data = [],
        strip_prefix = "",
        drc = False,
        report = True,
        threads = 1,
        quiet = False,
        visibility = None,
        **kwargs):
    """One stereotoon_bake per mesh in srcs, and a filegroup `name` of all their outputs.

    Args:
      name: the filegroup (bazel build //pkg:name cooks the folder).
      srcs: mesh files (labels or package-relative paths; typically a glob). Asset i is the
        target <srcs[i] without extension and strip_prefix>, e.g. models/hero.obj → models/hero
        with outputs bazel-bin/<pkg>/models/hero.glb, ...
      views: the views file shared by every asset, or a dict {src: views file} per asset
        (assets missing from the dict get the tool's default view).
      opts: bake options shared by every asset.
      data: extra files: a list shared by every asset, or a dict {src: [files]} per asset (a
        texture shared by all re-cooks all when it changes; per-asset lists re-cook one).
      strip_prefix: removed from the front of each target name.
      drc, report, threads, quiet: as in stereotoon_bake.
      visibility: of the filegroup and the bake targets.
      **kwargs: passed to every stereotoon_bake (tags, tool, ...).
    """
    targets = []
    seen = {}
    for src in srcs:
        asset = _asset_name(src, strip_prefix)
        if asset in seen:
            fail("stereotoon_bake_folder: %s and %s both give the target %s" %
                 (seen[asset], src, asset))
        seen[asset] = src
        asset_data = data.get(src, []) if type(data) == "dict" else data
        asset_views = views.get(src) if type(views) == "dict" else views
        stereotoon_bake(
            name = asset,
            src = src,
            views = asset_views,
            opts = opts,
            data = asset_data,
            drc = drc,
            report = report,
            threads = threads,
            quiet = quiet,
            visibility = visibility,
            **kwargs
        )
        targets.append(":" + asset)
    native.filegroup(name = name, srcs = targets, visibility = visibility)
