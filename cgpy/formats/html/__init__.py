"""A lab scene as one self-contained web page (``cgpy export --html``).

``page_document`` turns a scene and its compiled programs into the page's data (GLSL ES 3.00
text, the uniform plan with the state matrices the page computes itself, the mesh as base64
typed arrays, textures as PNG, the controls); ``write_page`` fills the packaged template
(``template.html`` with ``page.css`` and ``page.js``) with it.  The page draws a list of
passes, one for a lab scene; ``chain.chain_document`` writes a RetroArch chain's passes
(with ``chain.js`` as the page's script), CgFX techniques may add theirs later.
"""

from cgpy.formats.html.document import SUPPORTED_SUFFIXES, page_document, unsupported_input
from cgpy.formats.html.page import render_page, write_page

__all__ = [
    "SUPPORTED_SUFFIXES",
    "page_document",
    "render_page",
    "unsupported_input",
    "write_page",
]
