// kpa_frame_reader: reads a width x height frame of bytes from memory (contiguous, row stride
// width, any byte alignment) through the AXI4 read channels and streams it out as AXI4-Stream
// video (tuser on the first pixel, tlast on the last pixel of every line), for
// INPUT.FROM_MEMORY = 1 of the kpa_accel top.
//
// The frame's height enters only through bytes_i.
//
// Read bursts of up to MaxBeats beats (ARSIZE 3), never across a 4 KiB boundary, issued only
// while the word FIFO has room for every word requested and not yet taken (credit), so R is
// always ready. Words are unpacked to one pixel a cycle.
module kpa_frame_reader #(
  parameter int unsigned FifoDepth = 32,
  parameter int unsigned MaxBeats  = 16,
  localparam int unsigned CoordWidth = 11,
  localparam int unsigned Usage = $clog2(FifoDepth + 1)
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic                  start_i,     // one pulse; the inputs below are held until idle
  input  logic [63:0]           addr_i,
  input  logic [CoordWidth-1:0] width_i,
  input  logic [31:0]           bytes_i,     // width x height
  // AXI4 read channels.
  output logic                  arvalid_o,
  input  logic                  arready_i,
  output logic [63:0]           araddr_o,
  output logic [7:0]            arlen_o,
  input  logic                  rvalid_i,
  output logic                  rready_o,
  input  logic [63:0]           rdata_i,
  // Video out.
  output logic                  m_valid_o,
  input  logic                  m_ready_i,
  output logic [7:0]            m_data_o,
  output logic                  m_user_o,
  output logic                  m_last_o,
  output logic                  busy_o
);

  logic              ar_pend_q;
  logic [60:0]       wa_q;             // next word to request
  logic [31:0]       words_left_q;     // words not yet requested
  logic [31:0]       inflight_q;       // words requested, not yet received
  logic [63:0]       araddr_q;
  logic [7:0]        arlen_q;
  logic [31:0]       bytes_left_q;     // pixels not yet sent
  logic [2:0]        off_q;            // byte of the head word
  logic [CoordWidth-1:0] x_q;
  logic              first_q, busy_q;
  logic [Usage-1:0]  usage;
  logic              fifo_valid, fifo_ready, pop;
  logic [63:0]       fifo_data;
  logic [31:0]       len;              // beats of the next burst
  logic [31:0]       to_page;
  logic              issue, fire;

  assign to_page = 32'd512 - 32'(wa_q[8:0]);
  always_comb begin
    len = words_left_q;
    if (len > 32'(MaxBeats)) len = 32'(MaxBeats);
    if (len > to_page) len = to_page;
  end
  assign issue = busy_q && !ar_pend_q && (words_left_q != '0) &&
                 (inflight_q + 32'(usage) + len <= 32'(FifoDepth));

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q       <= 1'b0;
      ar_pend_q    <= 1'b0;
      wa_q         <= '0;
      words_left_q <= '0;
      inflight_q   <= '0;
      araddr_q     <= '0;
      arlen_q      <= '0;
      bytes_left_q <= '0;
      off_q        <= '0;
      x_q          <= '0;
      first_q      <= 1'b0;
    end else begin
      if (start_i) begin
        busy_q       <= 1'b1;
        wa_q         <= addr_i[63:3];
        words_left_q <= (32'(addr_i[2:0]) + bytes_i + 32'd7) >> 3;
        bytes_left_q <= bytes_i;
        off_q        <= addr_i[2:0];
        x_q          <= '0;
        first_q      <= 1'b1;
      end else begin
        if (issue) begin
          ar_pend_q    <= 1'b1;
          araddr_q     <= {wa_q, 3'b000};
          arlen_q      <= 8'(len - 1);
          wa_q         <= wa_q + 61'(len);
          words_left_q <= words_left_q - len;
        end else if (ar_pend_q && arready_i) begin
          ar_pend_q <= 1'b0;
        end
        inflight_q <= inflight_q + (issue ? len : 32'd0) - 32'(rvalid_i);
        if (fire) begin
          bytes_left_q <= bytes_left_q - 1'b1;
          off_q        <= off_q + 1'b1;
          first_q      <= 1'b0;
          x_q          <= (x_q == width_i - 1'b1) ? '0 : x_q + 1'b1;
        end
        if (busy_q && bytes_left_q == '0 && inflight_q == '0 && !ar_pend_q) busy_q <= 1'b0;
      end
    end
  end

  // The credit above keeps the FIFO from filling: R is always taken.
  assign rready_o = 1'b1;

  kpa_fifo #(.Width(64), .Depth(FifoDepth), .CreditOnly(1'b1)) u_words (
    .clk_i,
    .rst_ni,
    .in_valid_i (rvalid_i),
    .in_ready_o (fifo_ready),
    .in_data_i  (rdata_i),
    .out_valid_o(fifo_valid),
    .out_ready_i(pop),
    .out_data_o (fifo_data),
    .usage_o    (usage)
  );

  assign m_valid_o = busy_q && fifo_valid && (bytes_left_q != '0);
  assign m_data_o  = fifo_data[8*off_q +: 8];
  assign m_user_o  = first_q;
  assign m_last_o  = (x_q == width_i - 1'b1);
  assign fire      = m_valid_o && m_ready_i;
  assign pop       = fire && (off_q == 3'd7 || bytes_left_q == 32'd1);
  assign arvalid_o = ar_pend_q;
  assign araddr_o  = araddr_q;
  assign arlen_o   = arlen_q;
  assign busy_o    = busy_q;

`ifndef SYNTHESIS
  a_ar_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      arvalid_o && !arready_i |=> arvalid_o && $stable({araddr_o, arlen_o}));
  a_ar_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      arvalid_o |-> 32'(araddr_o[11:3]) + 32'(arlen_o) < 512);
  a_no_unasked_data: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rvalid_i |-> inflight_q != '0);
  // The credit keeps the FIFO from filling.
  a_r_room: assert property (@(posedge clk_i) disable iff (!rst_ni) rvalid_i |-> fifo_ready);
  a_start_idle: assert property (@(posedge clk_i) disable iff (!rst_ni)
      start_i |-> !busy_q);
  a_out_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      m_valid_o && !m_ready_i |=> m_valid_o && $stable({m_data_o, m_user_o, m_last_o}));
`endif

endmodule
