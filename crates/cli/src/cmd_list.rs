//! `nyquist list [CATEGORY [NAME]]`: what components exist and what they
//! take, from their own declarations (the sampler registry and each crate's
//! `ComponentInfo` tables), wrapped to the terminal.
//!
//! This module is presentation only: it gathers the declarations into one
//! shape ([`Entry`]), picks by category and name, and wraps the text.

use std::io::IsTerminal;

use nyquist_render::{
    film::film_infos, filter_infos, integrator_infos, light_infos, material_infos, texture_infos,
};
use nyquist_sampling::suggest::did_you_mean;
use nyquist_scene::info::ComponentInfo;
use nyquist_scene::{camera::camera_infos, shapes::shape_infos};

/// Arguments of `nyquist list`.
#[derive(clap::Args, Debug)]
pub struct ListArgs {
    /// A category (samplers, filters, integrators, shapes, materials, textures, lights,
    /// cameras, film; singular or plural): its components with their parameters.
    pub category: Option<String>,
    /// One component of the category, e.g. `nyquist list sampler hammersley`.
    pub name: Option<String>,
}

/// One parameter as listed.
struct Param {
    ty: &'static str,
    name: &'static str,
    /// Default as listed (`required`, `none`, a value or how it is derived).
    default: String,
    doc: &'static str,
}

/// One component as listed.
struct Entry {
    name: &'static str,
    aliases: &'static [&'static str],
    doc: &'static str,
    params: Vec<Param>,
}

/// A category of components.
struct Category {
    /// Plural name, as typed (`samplers`).
    key: &'static str,
    /// Singular name (`sampler`).
    singular: &'static str,
    /// Heading, with how a scene file and the command line name them.
    title: &'static str,
    entries: Vec<Entry>,
}

fn from_components(infos: &'static [ComponentInfo]) -> Vec<Entry> {
    infos
        .iter()
        .map(|i| Entry {
            name: i.name,
            aliases: &[],
            doc: i.doc,
            params: i
                .params
                .iter()
                .map(|p| Param {
                    ty: p.ty,
                    name: p.name,
                    default: p.default.to_string(),
                    doc: p.doc,
                })
                .collect(),
        })
        .collect()
}

fn categories() -> Vec<Category> {
    let samplers = nyquist_sampling::sampler_infos()
        .iter()
        .map(|i| Entry {
            name: i.name,
            aliases: i.aliases,
            doc: i.doc,
            params: i
                .params
                .iter()
                .map(|p| Param {
                    ty: p.ty,
                    name: p.name,
                    default: p.default.to_string(),
                    doc: p.doc,
                })
                .collect(),
        })
        .collect();
    let c = |key, singular, title, entries| Category {
        key,
        singular,
        title,
        entries,
    };
    vec![
        c(
            "samplers",
            "sampler",
            "Samplers (Sampler \"NAME\"; --sampler NAME)",
            samplers,
        ),
        c(
            "filters",
            "filter",
            "Filters (PixelFilter; --filter NAME)",
            from_components(filter_infos()),
        ),
        c(
            "integrators",
            "integrator",
            "Integrators (Integrator / SurfaceIntegrator; --integrator NAME)",
            from_components(integrator_infos()),
        ),
        c(
            "shapes",
            "shape",
            "Shapes (Shape)",
            from_components(shape_infos()),
        ),
        c(
            "materials",
            "material",
            "Materials (Material)",
            from_components(material_infos()),
        ),
        c(
            "textures",
            "texture",
            "Textures (Texture)",
            from_components(texture_infos()),
        ),
        c(
            "lights",
            "light",
            "Lights (LightSource, AreaLightSource)",
            from_components(light_infos()),
        ),
        c(
            "cameras",
            "camera",
            "Cameras (Camera)",
            from_components(camera_infos()),
        ),
        c("film", "film", "Film (Film)", from_components(film_infos())),
        c(
            "media",
            "medium",
            "Media (MakeNamedMedium \"name\" \"string type\" ...)",
            from_components(nyquist_render::media::medium_infos()),
        ),
    ]
}

/// Columns to wrap to: the terminal's width when standard output is one,
/// else `$COLUMNS`, else 80 (at least 40).
fn width() -> usize {
    let w = if std::io::stdout().is_terminal() {
        terminal_size::terminal_size().map(|(w, _)| w.0 as usize)
    } else {
        None
    };
    w.or_else(|| std::env::var("COLUMNS").ok()?.trim().parse().ok())
        .unwrap_or(80)
        .max(40)
}

/// Wraps `text` to `width` columns: the first line after `first`, the
/// others indented by `rest` spaces.
fn wrap(out: &mut String, text: &str, width: usize, first: &str, rest: usize) {
    let indent = " ".repeat(rest);
    // Words (and hyphenated names such as pbrt-v1) are never split.
    let opts = textwrap::Options::new(width)
        .initial_indent(first)
        .subsequent_indent(&indent)
        .word_splitter(textwrap::WordSplitter::NoHyphenation);
    for line in textwrap::wrap(text, opts) {
        out.push_str(&line);
        out.push('\n');
    }
}

/// The name line of an entry (`name (also: a, b): doc`).
fn entry_line(out: &mut String, e: &Entry, width: usize) {
    let aliases = if e.aliases.is_empty() {
        String::new()
    } else {
        format!(" (also: {})", e.aliases.join(", "))
    };
    wrap(
        out,
        &format!("{}{aliases}: {}", e.name, e.doc),
        width,
        "  ",
        6,
    );
}

/// An entry with its parameters, one per line:
/// `"type name" [default]  explanation`, wrapped under the explanation.
fn entry_with_params(out: &mut String, e: &Entry, width: usize) {
    entry_line(out, e, width);
    for p in &e.params {
        wrap(
            out,
            &format!("\"{} {}\" [{}]  {}", p.ty, p.name, p.default, p.doc),
            width,
            "      ",
            10,
        );
    }
}

fn find_category<'a>(cats: &'a [Category], word: &str) -> Result<&'a Category, String> {
    let w = word.to_ascii_lowercase();
    cats.iter()
        .find(|c| c.key == w || c.singular == w)
        .ok_or_else(|| {
            let keys: Vec<&str> = cats.iter().map(|c| c.key).collect();
            format!(
                "unknown category \"{word}\"{} (categories: {})",
                did_you_mean(&w, keys.iter().copied()),
                keys.join(", ")
            )
        })
}

/// The text of `nyquist list` for these arguments, wrapped to `width`.
fn listing(args: &ListArgs, width: usize) -> Result<String, String> {
    let cats = categories();
    let mut out = String::new();
    match (&args.category, &args.name) {
        (None, _) => {
            for (k, c) in cats.iter().enumerate() {
                if k > 0 {
                    out.push('\n');
                }
                wrap(&mut out, &format!("{}:", c.title), width, "", 4);
                for e in &c.entries {
                    entry_line(&mut out, e, width);
                }
            }
            out.push('\n');
            wrap(
                &mut out,
                "Parameters: `nyquist list CATEGORY` (e.g. `nyquist list samplers`) or \
                 `nyquist list CATEGORY NAME` (e.g. `nyquist list sampler hammersley`).",
                width,
                "",
                0,
            );
        }
        (Some(word), None) => {
            let c = find_category(&cats, word)?;
            wrap(&mut out, &format!("{}:", c.title), width, "", 4);
            for e in &c.entries {
                entry_with_params(&mut out, e, width);
            }
        }
        (Some(word), Some(name)) => {
            let c = find_category(&cats, word)?;
            let e = c
                .entries
                .iter()
                .find(|e| e.name == name || e.aliases.contains(&name.as_str()))
                .ok_or_else(|| {
                    let names: Vec<&str> = c.entries.iter().map(|e| e.name).collect();
                    format!(
                        "unknown {} \"{name}\"{} (known: {})",
                        c.singular,
                        did_you_mean(
                            name,
                            c.entries.iter().flat_map(
                                |e| std::iter::once(e.name).chain(e.aliases.iter().copied())
                            )
                        ),
                        names.join(", ")
                    )
                })?;
            wrap(&mut out, &format!("{}:", c.title), width, "", 4);
            entry_with_params(&mut out, e, width);
        }
    }
    Ok(out)
}

/// Runs `nyquist list`.
pub fn run(args: ListArgs) -> Result<(), String> {
    let text = listing(&args, width())?;
    crate::print_stdout(&text);
    Ok(())
}
