// kpa_mem_writer_burst: turns a stream of 64-bit words (word address, data, strobes) into AXI4
// INCR write bursts for the memory writer (rtl/kpa_mem_writer.sv): a data FIFO of the words
// and a command FIFO of the bursts (first word address, beats - 1).
//
// Word addresses are WaddrWidth bits: in the top a word offset in the port's buffer, whose
// address the writer adds at AW; page_i is the offset at which a 4 KiB page of the memory
// starts (the buffer's word address negated, modulo 512; 0 for full addresses). A word extends
// the open burst when it is the next word address, the burst has fewer than MaxBeats beats and
// the word does not start a 4 KiB page (so no burst crosses a 4 KiB boundary); otherwise the open burst is closed and the word opens a new one. in_close_i (with
// or without a word) closes the burst after the word. Closing takes effect one cycle later, so
// at most one command is pushed a cycle; a burst's command is pushed after its last word, so
// the arbiter never waits for data once it has taken a command.
module kpa_mem_writer_burst #(
  parameter int unsigned DataDepth = 32,
  parameter int unsigned CmdDepth  = 8,
  parameter int unsigned MaxBeats  = 16,
  parameter int unsigned Margin    = 8,   // words of room below which full_soon_o rises
  parameter int unsigned CmdMargin = 2,   // bursts of room below which full_soon_o rises
  parameter int unsigned WaddrWidth = 61
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic [8:0]  page_i,
  input  logic        in_valid_i,
  input  logic        in_close_i,
  output logic        in_ready_o,
  input  logic [WaddrWidth-1:0] in_waddr_i,
  input  logic [63:0] in_data_i,
  input  logic [7:0]  in_strb_i,
  output logic        cmd_valid_o,
  input  logic        cmd_ready_i,
  output logic [WaddrWidth-1:0] cmd_waddr_o,
  output logic [7:0]  cmd_len_o,
  output logic        dat_valid_o,
  input  logic        dat_ready_i,
  output logic [63:0] dat_data_o,
  output logic [7:0]  dat_strb_o,
  output logic        empty_o,     // no open burst, nothing queued
  output logic        urgent_o,    // the data FIFO is at least half full
  output logic        full_soon_o, // at most Margin words (or CmdMargin bursts) of room left
  output logic        fault_o      // a word or close arrived while not ready (sticky)
);

  localparam int unsigned DataUsage = $clog2(DataDepth + 1);
  localparam int unsigned CmdUsage  = $clog2(CmdDepth + 1);

  logic        open_q, close_pend_q;
  logic [WaddrWidth-1:0] start_q, next_q;
  logic [7:0]  len_q;
  logic        ext, closing, push_cmd, push_dat, dat_ready, cmd_ready;
  logic [DataUsage-1:0] dat_usage;
  logic [CmdUsage-1:0]  cmd_usage;
  logic        fault_q;

  assign in_ready_o = dat_ready && cmd_ready;
  assign ext      = in_valid_i && open_q && !close_pend_q && (in_waddr_i == next_q) &&
                    (32'(len_q) + 1 < 32'(MaxBeats)) && (in_waddr_i[8:0] != page_i);
  // The open burst closes this cycle: a pending close, or a word that does not extend it.
  assign closing  = open_q && (close_pend_q || (in_valid_i && !ext)) && in_ready_o;
  assign push_cmd = closing;
  assign push_dat = in_valid_i && in_ready_o;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      open_q       <= 1'b0;
      close_pend_q <= 1'b0;
      start_q      <= '0;
      next_q       <= '0;
      len_q        <= '0;
      fault_q      <= 1'b0;
    end else begin
      if ((in_valid_i || in_close_i) && !in_ready_o) fault_q <= 1'b1;
      if (push_dat) begin
        if (ext) begin
          len_q        <= len_q + 1'b1;
          close_pend_q <= in_close_i || (32'(len_q) + 2 == 32'(MaxBeats));
        end else begin
          open_q       <= 1'b1;
          start_q      <= in_waddr_i;
          len_q        <= '0;
          close_pend_q <= in_close_i || (MaxBeats == 1);
        end
        next_q <= in_waddr_i + 1'b1;
      end else if (closing) begin
        open_q       <= 1'b0;
        close_pend_q <= 1'b0;
      end else if (in_close_i && open_q) begin
        close_pend_q <= 1'b1;
      end
    end
  end

  kpa_fifo #(.Width(WaddrWidth + 8), .Depth(CmdDepth)) u_cmd (
    .clk_i,
    .rst_ni,
    .in_valid_i (push_cmd),
    .in_ready_o (cmd_ready),
    .in_data_i  ({start_q, len_q}),
    .out_valid_o(cmd_valid_o),
    .out_ready_i(cmd_ready_i),
    .out_data_o ({cmd_waddr_o, cmd_len_o}),
    .usage_o    (cmd_usage)
  );

  kpa_fifo #(.Width(64 + 8), .Depth(DataDepth)) u_dat (
    .clk_i,
    .rst_ni,
    .in_valid_i (push_dat),
    .in_ready_o (dat_ready),
    .in_data_i  ({in_strb_i, in_data_i}),
    .out_valid_o(dat_valid_o),
    .out_ready_i(dat_ready_i),
    .out_data_o ({dat_strb_o, dat_data_o}),
    .usage_o    (dat_usage)
  );

  assign empty_o  = !open_q && (dat_usage == '0) && (cmd_usage == '0);
  assign urgent_o = 32'(dat_usage) >= DataDepth / 2;
  assign full_soon_o = (32'(dat_usage) + Margin >= DataDepth) ||
                       (32'(cmd_usage) + CmdMargin >= CmdDepth);
  assign fault_o = fault_q;

`ifndef SYNTHESIS
  // A burst never crosses a 4 KiB page: its words stay in the page of its first word.
  a_no_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      push_cmd |-> 32'(9'(start_q[8:0] - page_i)) + 32'(len_q) < 512);
  a_len: assert property (@(posedge clk_i) disable iff (!rst_ni)
      push_cmd |-> 32'(len_q) < 32'(MaxBeats));
`endif

endmodule
