//! A small SVG writer over `xmlwriter`: the shapes the drawing uses, in screen pixels.

use xmlwriter::{Indent, Options, XmlWriter};

/// A point on the drawing, in pixels (y down).
pub type Px = (f64, f64);

/// How a stroke looks.
#[derive(Clone, Copy, Debug)]
pub struct Stroke {
    pub color: &'static str,
    pub width: f64,
    /// `stroke-dasharray`, `None` for a solid line.
    pub dash: Option<&'static str>,
}

impl Stroke {
    pub const fn solid(color: &'static str, width: f64) -> Stroke {
        Stroke { color, width, dash: None }
    }

    pub const fn dashed(self, dash: &'static str) -> Stroke {
        Stroke { dash: Some(dash), ..self }
    }
}

/// A coordinate on the drawing: three decimals (a thousandth of a pixel).
fn c(x: f64) -> String {
    let s = format!("{x:.3}");
    if s == "-0.000" { "0.000".to_string() } else { s }
}

/// `x` with at most `digits` decimals, trailing zeros left out (`0.5`, `-1.25`, `0`): numbers
/// that a reader parses back, the same text on every machine unless a value lies within an ulp
/// of a rounding boundary.
pub fn decimal(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

/// The document being written.
pub struct Svg {
    w: XmlWriter,
}

impl Svg {
    /// `<svg>` of `width` × `height` pixels, with `attributes` on the root.
    pub fn new(width: f64, height: f64, attributes: &[(&str, String)]) -> Svg {
        let mut w =
            XmlWriter::new(Options { use_single_quote: false, indent: Indent::Spaces(1), ..Options::default() });
        w.start_element("svg");
        w.write_attribute("xmlns", "http://www.w3.org/2000/svg");
        w.write_attribute("width", &width);
        w.write_attribute("height", &height);
        w.write_attribute_fmt("viewBox", format_args!("0 0 {width} {height}"));
        for (name, value) in attributes {
            w.write_attribute(name, value);
        }
        Svg { w }
    }

    /// `<title>`: what a viewer shows as the document's name.
    pub fn title(&mut self, text: &str) {
        self.w.start_element("title");
        self.w.set_preserve_whitespaces(true);
        self.w.write_text(text);
        self.w.end_element();
        self.w.set_preserve_whitespaces(false);
    }

    /// Opens `<g class="…">`; [`Svg::end`] closes it.
    pub fn group(&mut self, class: &str) {
        self.w.start_element("g");
        self.w.write_attribute("class", class);
    }

    pub fn end(&mut self) {
        self.w.end_element();
    }

    fn stroke(&mut self, s: Stroke) {
        self.w.write_attribute("stroke", s.color);
        self.w.write_attribute("stroke-width", &s.width);
        if let Some(d) = s.dash {
            self.w.write_attribute("stroke-dasharray", d);
        }
    }

    pub fn rect(&mut self, (x, y): Px, (w, h): (f64, f64), fill: &str, stroke: Option<Stroke>) {
        self.w.start_element("rect");
        self.w.write_attribute("x", &c(x));
        self.w.write_attribute("y", &c(y));
        self.w.write_attribute("width", &c(w));
        self.w.write_attribute("height", &c(h));
        self.w.write_attribute("fill", fill);
        if let Some(s) = stroke {
            self.stroke(s);
        }
        self.w.end_element();
    }

    /// An open polyline (round joins and caps), its repeated points left out; nothing when
    /// every point is the same.
    pub fn polyline(&mut self, points: &[Px], s: Stroke) {
        let mut points = points.to_vec();
        points.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
        if points.len() < 2 {
            return;
        }
        self.w.start_element("polyline");
        let list: Vec<String> = points.iter().map(|&(x, y)| format!("{},{}", c(x), c(y))).collect();
        self.w.write_attribute("points", &list.join(" "));
        self.w.write_attribute("fill", "none");
        self.stroke(s);
        self.w.write_attribute("stroke-linecap", "round");
        self.w.write_attribute("stroke-linejoin", "round");
        self.w.end_element();
    }

    pub fn line(&mut self, a: Px, b: Px, s: Stroke) {
        self.polyline(&[a, b], s);
    }

    /// A closed, filled polygon.
    pub fn polygon(&mut self, points: &[Px], fill: &str, stroke: Option<Stroke>) {
        self.w.start_element("polygon");
        let list: Vec<String> = points.iter().map(|&(x, y)| format!("{},{}", c(x), c(y))).collect();
        self.w.write_attribute("points", &list.join(" "));
        self.w.write_attribute("fill", fill);
        if let Some(s) = stroke {
            self.stroke(s);
        }
        self.w.end_element();
    }

    /// A circle, its centre to a thousandth of a pixel.
    pub fn circle(&mut self, (x, y): Px, r: f64, fill: &str, stroke: Option<Stroke>) {
        self.w.start_element("circle");
        self.w.write_attribute("cx", &c(x));
        self.w.write_attribute("cy", &c(y));
        self.w.write_attribute("r", &r);
        self.w.write_attribute("fill", fill);
        if let Some(s) = stroke {
            self.stroke(s);
        }
        self.w.end_element();
    }

    /// A circle whose centre a reader reads back: written to 1e-9 px.
    pub fn exact_circle(&mut self, (x, y): Px, r: f64, fill: &str, data: &[(&str, String)]) {
        self.w.start_element("circle");
        for (name, value) in data {
            self.w.write_attribute(name, value);
        }
        self.w.write_attribute("cx", &decimal(x, 9));
        self.w.write_attribute("cy", &decimal(y, 9));
        self.w.write_attribute("r", &r);
        self.w.write_attribute("fill", fill);
        self.w.end_element();
    }

    /// Text centred on `at` (`anchor`: `start`, `middle`, `end`).
    pub fn text(&mut self, at: Px, text: &str, size: f64, color: &str, anchor: &str) {
        self.w.start_element("text");
        self.w.write_attribute("x", &c(at.0));
        self.w.write_attribute("y", &c(at.1 + size * 0.35));
        self.w.write_attribute("font-family", "sans-serif");
        self.w.write_attribute("font-size", &size);
        self.w.write_attribute("fill", color);
        self.w.write_attribute("text-anchor", anchor);
        self.w.set_preserve_whitespaces(true);
        self.w.write_text(text);
        self.w.end_element();
        self.w.set_preserve_whitespaces(false);
    }

    /// The document's text.
    pub fn finish(self) -> String {
        let mut s = self.w.end_document();
        s.push('\n');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::decimal;

    #[test]
    fn decimals_leave_out_trailing_zeros() {
        for (x, digits, want) in [(0.5, 9, "0.5"), (-1.25, 9, "-1.25"), (0.0, 9, "0"), (-1e-12, 9, "0"), (2.0, 3, "2")]
        {
            assert_eq!(decimal(x, digits), want);
        }
        assert_eq!(decimal(1.0 / 3.0, 12), "0.333333333333");
    }
}
