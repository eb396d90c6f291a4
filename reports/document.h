// A small document model (sections of paragraphs, lists, tables, figures,
// code) rendered to Markdown and to self-contained HTML.
#pragma once

#include <string>
#include <vector>

namespace bearing_cert {

/// A table: header cells and rows of cells (inline markup allowed).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// A figure: stem.png shown, stem.svg linked, both beside the document.
struct FigureRef {
  std::string stem, title, paper, caption;
};

/// One block of a section. Text uses a tiny inline markup: `code`, **bold**,
/// [text](url), and a backslash before a character to take it literally.
struct Block {
  enum class Kind { kParagraph, kList, kTable, kFigure, kCode, kAnimation };
  Kind kind = Kind::kParagraph;
  std::string text;                ///< paragraph or code
  std::vector<std::string> items;  ///< list items
  Table table;
  FigureRef figure;

  static Block Paragraph(std::string text);
  static Block List(std::vector<std::string> items);
  static Block Tab(Table table);
  static Block Figure(FigureRef figure);
  static Block Code(std::string text);
  /// An animated SVG (stem.svg beside the document), shown with <object> in
  /// HTML and linked from Markdown.
  static Block Animation(FigureRef figure);
};

struct Section {
  std::string id;  ///< HTML anchor, e.g. "rigidity"
  std::string title;
  std::vector<Block> blocks;
};

struct Document {
  /// The verdict in one line: the first line of the Markdown and the first
  /// element of the HTML body.
  std::string verdict;
  /// "verified", "refuted" or "inconclusive" (colours the HTML verdict).
  std::string verdict_class;
  std::string title;
  std::vector<Section> sections;
};

/// Escapes text from outside (file names, formation names) for the inline markup.
std::string Literal(const std::string& text);

/// Markdown (GitHub flavour): first line `# <verdict>`.
std::string ToMarkdown(const Document& doc);

/// One self-contained HTML page (inline CSS, no scripts, no network): the
/// figures are `<img src="stem.png">` beside it, each linking its SVG.
std::string ToHtml(const Document& doc);

}  // namespace bearing_cert
