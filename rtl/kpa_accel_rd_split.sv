// kpa_accel_rd_split: one describe engine's read requests (kpa_describe's rd_req_*: a word
// address and 1..15 beats) onto an AXI4 read address channel, split in two bursts where a
// request crosses a 4 KiB page. The data returns in order, so the two bursts' beats follow each
// other on R and the engine sees one request's beats, as it asked. One request at a time: the
// next is taken once the last burst's address is accepted.
module kpa_accel_rd_split (
  input  logic        clk_i,
  input  logic        rst_ni,
  input  logic        en_i,           // requests are taken only while high
  input  logic        req_valid_i,
  output logic        req_ready_o,
  input  logic [63:0] req_addr_i,
  input  logic [3:0]  req_beats_i,
  output logic        arvalid_o,
  input  logic        arready_i,
  output logic [63:0] araddr_o,
  output logic [7:0]  arlen_o
);

  logic        pend_q, second_q;
  logic [63:0] addr_q, addr2_q;
  logic [7:0]  len_q, len2_q;
  logic [9:0]  to_page;

  assign to_page     = 10'd512 - 10'(req_addr_i[11:3]);
  assign req_ready_o = en_i && !pend_q && !second_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      pend_q   <= 1'b0;
      second_q <= 1'b0;
      addr_q   <= '0;
      addr2_q  <= '0;
      len_q    <= '0;
      len2_q   <= '0;
    end else begin
      if (req_valid_i && req_ready_o) begin
        pend_q <= 1'b1;
        addr_q <= req_addr_i;
        if (10'(req_beats_i) > to_page) begin
          len_q    <= 8'(to_page - 1'b1);
          second_q <= 1'b1;
          addr2_q  <= {req_addr_i[63:12] + 1'b1, 12'd0};
          len2_q   <= 8'(10'(req_beats_i) - to_page - 1'b1);
        end else begin
          len_q <= 8'(req_beats_i) - 8'd1;
        end
      end else if (pend_q && arready_i) begin
        if (second_q) begin
          addr_q   <= addr2_q;
          len_q    <= len2_q;
          second_q <= 1'b0;
        end else begin
          pend_q <= 1'b0;
        end
      end
    end
  end

  assign arvalid_o = pend_q;
  assign araddr_o  = addr_q;
  assign arlen_o   = len_q;

`ifndef SYNTHESIS
  a_ar_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      arvalid_o && !arready_i |=> arvalid_o && $stable({araddr_o, arlen_o}));
  a_ar_4k: assert property (@(posedge clk_i) disable iff (!rst_ni)
      arvalid_o |-> 32'(araddr_o[11:3]) + 32'(arlen_o) < 512);
`endif

endmodule
