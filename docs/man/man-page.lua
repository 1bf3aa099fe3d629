-- pandoc Lua filter that makes a docs page a man page (cmake/GyrodManPages.cmake):
-- - the page's title "# gyroctl: the client of gyrod" becomes the NAME section
--   "gyroctl - the client of gyrod" (the name from the metadata `manname`), what
--   follows it DESCRIPTION, and every
--   other heading moves up one level (## is a man page's section, ### a subsection);
-- - a link within the page or to another docs page keeps its text only;
-- - a terminal is 80 columns, and the docs' wide tables (key | type | default | meaning)
--   do not fit in it: each table row becomes a definition-list item, the first cell the
--   term and every other cell a paragraph "header: cell" (the cell alone when its column
--   has no header).

local function name_section(title, manname)
  local description = title:match("^[^:]*:%s*(.+)$") or title
  return {
    pandoc.Header(1, { pandoc.Str("NAME") }),
    pandoc.Para({ pandoc.Str(manname ~= "" and manname or title), pandoc.Space(), pandoc.Str("-"), pandoc.Space(),
                  pandoc.Str(description) }),
  }
end

function Pandoc(doc)
  local manname = pandoc.utils.stringify(doc.meta.manname or "")
  local blocks = pandoc.List()
  local seen_title = false
  for i, block in ipairs(doc.blocks) do
    if block.t == "Header" and block.level == 1 and not seen_title then
      seen_title = true
      blocks:extend(name_section(pandoc.utils.stringify(block.content), manname))
      local next_block = doc.blocks[i + 1]
      if next_block and next_block.t ~= "Header" then blocks:insert(pandoc.Header(1, { pandoc.Str("DESCRIPTION") })) end
    elseif block.t == "Header" then
      if block.level > 1 then block.level = block.level - 1 end
      -- A man page's sections are in capitals (SYNOPSIS, OPTIONS, ...).
      -- Its words, not its code: "[sim] — the simulated measurement (`source.uri = "sim"`)".
      if block.level == 1 then
        for _, inline in ipairs(block.content) do
          if inline.t == "Str" then inline.text = inline.text:upper() end
        end
      end
      blocks:insert(block)
    else
      blocks:insert(block)
    end
  end
  return pandoc.Pandoc(blocks, doc.meta)
end

function Link(link)
  if link.target:match("^#") or not link.target:match("^%a+:") then return link.content end
  return link
end

function Image(image)
  return image.caption
end

local function cell_inlines(cell)
  return pandoc.utils.blocks_to_inlines(cell.contents)
end

local function header_texts(tbl)
  local headers = {}
  if #tbl.head.rows > 0 then
    for i, cell in ipairs(tbl.head.rows[1].cells) do
      headers[i] = cell_inlines(cell)
    end
  end
  return headers
end

function Table(tbl)
  local headers = header_texts(tbl)
  local items = {}
  for _, body in ipairs(tbl.bodies) do
    for _, row in ipairs(body.body) do
      local term = cell_inlines(row.cells[1])
      local lines = pandoc.List()
      for i = 2, #row.cells do
        local text = cell_inlines(row.cells[i])
        if #text > 0 then
          local line = pandoc.List()
          if headers[i] and #headers[i] > 0 then
            line:extend({ pandoc.Emph(headers[i]), pandoc.Str(":"), pandoc.Space() })
          end
          line:extend(text)
          lines:insert(pandoc.Para(line))
        end
      end
      table.insert(items, { term, { lines } })
    end
  end
  return pandoc.DefinitionList(items)
end
